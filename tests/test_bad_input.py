"""Bad input: one line on stderr naming what is wrong, exit code 2, no traceback, within
seconds, and every file that existed before is unchanged (nothing destroyed, nothing made to
look finished)."""

from __future__ import annotations

import json
import os
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import pytest

from sumo_lpv.cli import main


@dataclass
class Ctx:
    tmp: Path
    nets: dict[str, Path]

    def write(self, name: str, text: str | bytes) -> Path:
        path = self.tmp / name
        path.parent.mkdir(parents=True, exist_ok=True)
        if isinstance(text, bytes):
            path.write_bytes(text)
        else:
            path.write_text(text)
        return path

    def scenario(self, body: str, net: str = "straight") -> str:
        """A scenario .toml on ``net`` (a short one, no traffic) with ``body`` appended."""
        head = f'network = "{self.nets[net]}"\nduration = 20.0\ndensity = 0.0\n'
        return str(self.write("s.toml", head + body))

    def net(self, name: str = "straight") -> str:
        return str(self.nets[name])

    def finished_run(self, name: str = "earlier") -> Path:
        """A folder that looks like a finished run (its files must survive)."""
        folder = self.tmp / name
        self.write(f"{name}/summary.json", json.dumps({"status": "completed"}))
        self.write(f"{name}/trajectory.csv", "time_s,x_m\n0.0,1.0\n")
        self.write(f"{name}/config.toml", 'network = "x"\n')
        return folder

    def study(self, body: str) -> str:
        return str(self.write("study.toml", f'network = "{self.nets["grid3"]}"\n'
                                            f'duration = 10.0\n{body}'))


# (arguments, texts the one line must hold); arguments are built in a fresh tmp folder.
RUN = ("--quiet", "--no-plots")
CASES: dict[str, tuple[Callable[[Ctx], list[str]], tuple[str, ...]]] = {
    # targets and files
    "missing target": (lambda c: ["run", str(c.tmp / "none.net.xml")], ("none.net.xml",)),
    "unknown target kind": (lambda c: ["run", str(c.write("x.txt", "hi"))], ("x.txt",)),
    "garbage network": (lambda c: ["run", str(c.write("bad.net.xml", "<net><edge id='x'"))],
                        ("bad.net.xml", "'network'")),
    "folder without network": (lambda c: ["run", str((c.tmp / "d").mkdir() or c.tmp / "d")],
                               ("exactly one .net.xml",)),
    "malformed toml": (lambda c: ["run", str(c.write("s.toml", "network = [unclosed\n"))],
                       ("s.toml", "malformed")),
    "binary toml": (lambda c: ["run", str(c.write("s.toml", b"\x00\xff\xfe\x81binary"))],
                    ("s.toml",)),
    "toml without network": (lambda c: ["run", str(c.write("s.toml", "seed = 3\n"))],
                             ("s.toml", "'network'")),
    "unknown key": (lambda c: ["run", c.scenario("[planner]\nmax_sped = 3\n")],
                    ("s.toml", "planner.max_sped")),
    "unknown top-level key": (lambda c: ["run", c.scenario("speed = 3\n")], ("'speed'",)),
    "table not a table": (lambda c: ["run", c.scenario("ego = 3\n")], ("'ego'",)),
    "wrong type": (lambda c: ["run", c.scenario("seed = 'one'\n")], ("'seed'", "integer")),
    "malformed sumocfg": (lambda c: ["run", str(c.write("x.sumocfg", "<configuration"))],
                          ("x.sumocfg",)),
    "sumocfg without net-file": (
        lambda c: ["run", str(c.write("x.sumocfg", "<configuration><input/></configuration>"))],
        ("x.sumocfg", "net-file")),
    "sumocfg as the network": (
        lambda c: ["run", str(c.write(
            "s.toml", f'network = "{c.write("x.sumocfg", "<configuration/>")}"\n'))],
        ("s.toml", "'network'", "'sumocfg'")),
    "sumocfg key names a missing file": (
        lambda c: ["run", c.scenario(f'sumocfg = "{c.tmp / "gone.sumocfg"}"\n')],
        ("'sumocfg'", "gone.sumocfg")),
    "routes name a missing file": (lambda c: ["run", c.scenario('routes = ["nope.rou.xml"]\n')],
                                   ("'routes'", "nope.rou.xml")),
    # numbers out of range
    "negative density": (lambda c: ["run", c.net(), "--density", "-1"], ("'density'",)),
    "infinite density": (lambda c: ["run", c.net(), "--density", "inf"], ("'density'",)),
    "nan density": (lambda c: ["run", c.net(), "--density", "nan"], ("'density'",)),
    "density above the maximum": (lambda c: ["run", c.net(), "--density", "1e6"],
                                  ("'density'", "<=")),
    "traffic too large": (lambda c: ["run", c.net("grid3"), "--density", "1000", "--duration",
                                      "1e7"], ("'density'", "'duration'", "vehicles")),
    "zero duration": (lambda c: ["run", c.net(), "--duration", "0"], ("'duration'",)),
    "infinite duration": (lambda c: ["run", c.net(), "--duration", "inf"], ("'duration'",)),
    "nan duration": (lambda c: ["run", c.net(), "--duration", "nan"], ("'duration'",)),
    "duration not a number": (lambda c: ["run", c.net(), "--duration", "long"],
                              ("--duration",)),
    "negative seed": (lambda c: ["run", c.net(), "--seed", "-1"], ("'seed'",)),
    "seed beyond SUMO's range": (lambda c: ["run", c.net(), "--seed", "99999999999"],
                                 ("'seed'",)),
    "seed not an integer": (lambda c: ["run", c.net(), "--seed", "1.5"], ("--seed",)),
    "unknown controller": (lambda c: ["run", c.net(), "--controller", "mpc"],
                           ("'controller'", "lpv")),
    "unknown traffic routing": (lambda c: ["run", c.scenario('traffic_routing = "sumo"\n')],
                                ("'traffic_routing'", "duarouter or insertion")),
    "infinite depart": (lambda c: ["run", c.scenario("[ego]\ndepart = inf\n")],
                        ("'ego.depart'",)),
    "negative depart": (lambda c: ["run", c.scenario("[ego]\ndepart = -1.0\n")],
                        ("'ego.depart'",)),
    "depart after the end": (lambda c: ["run", c.scenario("[ego]\ndepart = 30.0\n")],
                             ("'ego.depart'", "duration")),
    "negative min_route_length": (
        lambda c: ["run", c.scenario("[ego]\nmin_route_length = -5.0\n")],
        ("'ego.min_route_length'",)),
    "empty vehicle_id": (lambda c: ["run", c.scenario('[ego]\nvehicle_id = ""\n')],
                         ("'ego.vehicle_id'",)),
    "zero planner value": (lambda c: ["run", c.scenario("[planner]\nmax_speed = 0.0\n")],
                           ("'planner.max_speed'",)),
    "infinite planner value": (lambda c: ["run", c.scenario("[planner]\nhorizon = inf\n")],
                               ("'planner.horizon'",)),
    "step length": (lambda c: ["run", c.scenario("[sumo]\nstep_length = 0.2\n")],
                    ("'sumo.step_length'",)),
    "unknown backend": (lambda c: ["run", c.scenario('[sumo]\nbackend = "tcp"\n')],
                        ("'sumo.backend'",)),
    "bad log rate": (lambda c: ["run", c.net(), "--log-rate", "often"], ("--log-rate",)),
    # the ego's route
    "ego route of commas": (lambda c: ["run", c.net(), "--ego-route", ","], ("--ego-route",)),
    "ego route empty": (lambda c: ["run", c.net(), "--ego-route", ""], ("--ego-route",)),
    "ego route and from": (lambda c: ["run", c.net(), "--ego-route", "AB", "--ego-from", "AB",
                                      "--ego-to", "BC"], ("--ego-route", "--ego-from")),
    "ego from without to": (lambda c: ["run", c.net(), "--ego-from", "AB"], ("--ego-to",)),
    "route not connected": (lambda c: ["run", c.scenario('[ego]\nroute = ["BC", "AB"]\n')],
                            ("s.toml", "'ego'", "not connected")),
    "route edge unknown": (lambda c: ["run", c.net(), "--ego-route", "AB,XY"],
                           ("straight.net.xml", "'ego'", "XY")),
    "from edge unknown": (lambda c: ["run", c.net(), "--ego-from", "QQ", "--ego-to", "BC"],
                          ("'ego'", "QQ")),
    "no path from to": (lambda c: ["run", c.net(), "--ego-from", "BC", "--ego-to", "AB"],
                        ("'ego'", "no route")),
    "random route too long": (
        lambda c: ["run", c.scenario("[ego]\nmin_route_length = 5000.0\n")],
        ("'ego'", "5000")),
    # SUMO refusing what it was given
    "unknown SUMO option": (
        lambda c: ["run", c.scenario('[ego]\nroute = ["AB", "BC"]\n'
                                     '[sumo]\nextra_args = ["--no-such-option"]\n')],
        ("SUMO", "no-such-option")),
    "garbage route file": (
        lambda c: ["run", c.scenario(f'routes = ["{c.write("g.rou.xml", "<routes><veh")}"]\n'
                                     '[ego]\nroute = ["AB", "BC"]\n')],
        ("SUMO",)),
    "route file of another network": (
        lambda c: ["run", c.scenario(
            f'routes = ["{c.write("o.rou.xml", OTHER_NETWORK_ROUTES)}"]\n'
            '[ego]\nroute = ["AB", "BC"]\n')],
        ("SUMO", "A0B0")),
    "sumocfg naming an unknown route": (
        lambda c: ["run", str(c.write("u.sumocfg", SUMOCFG.format(net=c.net(),
                                                             routes=c.write("u.rou.xml",
                                                                            UNKNOWN_ROUTE)))),
                   "--ego-route", "AB,BC"],
        ("SUMO", "nowhere")),
    # output folders
    "out is a file": (lambda c: ["run", c.net(), "--out", str(c.write("f.txt", "keep"))],
                      ("f.txt", "file")),
    "out under a file": (lambda c: ["run", c.net(), "--out",
                                    str(c.write("f.txt", "keep") / "run")], ("f.txt",)),
    "out holds a run": (lambda c: ["run", c.scenario('[ego]\nroute = ["AB", "BC"]\n'),
                                   "--out", str(c.finished_run())],
                        ("earlier", "--overwrite")),
    "bad route, --overwrite of a finished run": (
        lambda c: ["run", c.scenario('[ego]\nroute = ["BC", "AB"]\n'), "--out",
                   str(c.finished_run()), "--overwrite"], ("not connected",)),
    # batch, report, plot, networks
    "study file missing": (lambda c: ["batch", str(c.tmp / "nothing.toml")],
                           ("nothing.toml",)),
    "study without vary": (lambda c: ["batch", c.study("")], ("study.toml", "vary")),
    "study with a bad run": (lambda c: ["batch", c.study("[vary]\ndensity = [10, -5]\n")],
                             ("study.toml", "density")),
    "zero workers": (lambda c: ["batch", c.study("[vary]\nseed = [1]\n"), "--workers", "0"],
                     ("--workers",)),
    "malformed scheduler": (lambda c: ["batch", c.study("[vary]\nseed = [1]\n"),
                                       "--scheduler", "foo://x"], ("--scheduler", "foo://x")),
    "scheduler without port": (lambda c: ["batch", c.study("[vary]\nseed = [1]\n"),
                                          "--scheduler", "tcp://localhost"],
                               ("--scheduler",)),
    "malformed scheduler key": (lambda c: ["batch", c.study('scheduler = "foo://x"\n'
                                                           "[vary]\nseed = [1]\n")],
                                ("study.toml", "'scheduler'", "foo://x")),
    "study out is a file": (lambda c: ["batch", c.study("[vary]\nseed = [1]\n"), "--out",
                                       str(c.write("f.txt", "keep"))], ("--out", "f.txt")),
    "report without results": (lambda c: ["report", str(c.tmp)], ("results.csv",)),
    "report on empty results": (lambda c: ["report", str(c.write("r/results.csv", "").parent)],
                                ("results.csv", "empty")),
    "report on foreign results": (
        lambda c: ["report", str(c.write("r/results.csv", "a,b\n1,2\n").parent)],
        ("results.csv", "no column 'run'")),
    "report on binary results": (
        lambda c: ["report", str(c.write("r/results.csv", b"\xff\xfe\x00\x81" * 50).parent)],
        ("results.csv",)),
    "plot without trajectory": (lambda c: ["plot", str(c.tmp)], ("trajectory.csv",)),
    "plot on empty trajectory": (
        lambda c: ["plot", str(c.write("p/trajectory.csv", "").parent)],
        ("trajectory.csv", "empty")),
    "plot on a header only": (
        lambda c: ["plot", str(c.write("p/trajectory.csv", HEADER).parent)],
        ("trajectory.csv", "no rows")),
    "plot on a foreign csv": (
        lambda c: ["plot", str(c.write("p/trajectory.csv", "a,b\n1,2\n").parent)],
        ("trajectory.csv", "time_s")),
    "unknown network to build": (lambda c: ["networks", "build", "atlantis"], ("atlantis",)),
    "unknown command": (lambda c: ["fly"], ("fly",)),
}

OTHER_NETWORK_ROUTES = ('<routes>\n<route id="r" edges="A0B0 B0C0"/>\n'
                        '<vehicle id="v" route="r" depart="0"/>\n</routes>\n')
UNKNOWN_ROUTE = '<routes>\n<vehicle id="v" route="nowhere" depart="0"/>\n</routes>\n'
SUMOCFG = ('<configuration>\n<input>\n<net-file value="{net}"/>\n'
           '<route-files value="{routes}"/>\n</input>\n</configuration>\n')
HEADER = ("time_s,x_m,y_m,yaw_rad,speed_mps,slip_rad,yaw_rate_radps,force_n,steer_rad,x_ref_m,"
          "y_ref_m,yaw_ref_rad,speed_ref_mps,yaw_rate_ref_radps,err_long_m,err_lat_m,"
          "err_yaw_rad,edge,lane,leader_id,leader_gap_m,tls_state\n")


def snapshot(folder: Path) -> dict[Path, bytes]:
    return {p: p.read_bytes() for p in folder.rglob("*") if p.is_file()}


def test_there_are_at_least_forty_bad_inputs():
    assert len(CASES) >= 40


@pytest.mark.parametrize("case", sorted(CASES))
def test_bad_input_is_one_line_exit_2_and_nothing_earlier_changes(case, networks, tmp_path,
                                                                 capfd, own_signals):
    build, expected = CASES[case]
    ctx = Ctx(tmp_path / "work", networks)
    ctx.tmp.mkdir()
    args = build(ctx)
    if args[0] == "run" and "--out" not in args:
        args += ["--out", str(ctx.tmp / "out")]
    if args[0] == "run":
        args += RUN
    before = snapshot(ctx.tmp)
    assert main(args) == 2
    out, err = capfd.readouterr()
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert "Traceback" not in err and out == "", (out, err)
    for text in expected:
        assert text in lines[0], (text, lines[0])
    after = snapshot(ctx.tmp)
    assert {p: after.get(p) for p in before} == before  # every earlier file unchanged
    summary = ctx.tmp / "out" / "summary.json"
    if summary.exists():  # a run that failed after it started says so
        assert json.loads(summary.read_text())["status"] == "failed"
        assert "SUMO" in lines[0]  # only SUMO's refusals come after the folder is claimed


def test_unwritable_run_folder_is_one_line(networks, tmp_path, capfd, own_signals):
    if os.geteuid() == 0:
        if not Path("/sys").is_dir():
            pytest.skip("no folder a superuser cannot write")
        out = Path("/sys/sumo-lpv-test-run")
    else:
        locked = tmp_path / "locked"
        locked.mkdir(mode=0o500)
        out = locked / "run"
    assert main(["run", str(networks["straight"]), "--ego-route", "AB,BC", "--duration", "5",
                 "--density", "0", "--out", str(out), *RUN]) == 2
    lines = capfd.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and str(out) in lines[0], lines


def options(*args: str) -> dict:
    from sumo_lpv.cli import _run_overrides, build_parser

    return _run_overrides(build_parser().parse_args(["run", *args]))


def test_ego_options_replace_the_folders_whole_route_choice():
    from sumo_lpv.config import load_scenario

    folder = Path(__file__).resolve().parents[1] / "networks" / "barcelona_grid"
    shipped = load_scenario(folder)
    assert shipped.ego.via  # the folder's scenario.toml has a via list ...
    mine = load_scenario(folder, options(str(folder), "--ego-from", "C2n0", "--ego-to", "C2n2"))
    assert (mine.ego.origin, mine.ego.destination, mine.ego.via) == ("C2n0", "C2n2", ())
    given = load_scenario(folder, options(str(folder), "--ego-route", "C2n0, C2n1"))
    assert given.ego.route == ("C2n0", "C2n1")  # ... that --ego-route does not collide with
    assert (given.ego.origin, given.ego.destination, given.ego.via) == ("", "", ())


def test_an_out_folder_with_comma_and_double_dash_runs_with_traffic(networks, tmp_path, capfd,
                                                                    own_signals):
    out = tmp_path / "run,one--two"
    assert main(["run", str(networks["grid3"]), "--duration", "30", "--density", "40",
                 "--out", str(out), *RUN]) == 0, capfd.readouterr().err
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] in ("completed", "duration_reached")
    assert summary["mean_vehicles"] > 1  # the random traffic was loaded
