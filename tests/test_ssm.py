"""The ego's surrogate safety measures from SUMO's SSM device output."""

from __future__ import annotations

import pytest

from sumo_lpv.sumo.ssm import read_safety_measures

INVALID = "-" + str(int(1.7976931348623157e308)) + ".00"  # -DBL_MAX as SUMO prints it
LOG = """<?xml version="1.0" encoding="UTF-8"?>
<SSMLog>
    <conflict begin="118.00" end="136.00" ego="ego" foe="bg20">
        <minTTC time="122.00" position="620.48,560.62" type="2" value="1.77" speed="11.32"/>
        <maxDRAC time="122.00" position="620.48,560.62" type="2" value="3.21" speed="11.32"/>
        <PET time="NA" position="NA" type="NA" value="NA" speed="NA"/>
    </conflict>
    <conflict begin="123.00" end="133.00" ego="ego" foe="bg104">
        <minTTC time="NA" position="NA" type="NA" value="NA" speed="NA"/>
        <maxDRAC time="127.00" position="-4.80,962.70" type="3" value="0.98" speed="0.00"/>
        <PET time="130.00" position="1,2" type="9" value="0.60" speed="3.0"/>
    </conflict>
    <conflict begin="140.00" end="146.00" ego="ego" foe="bg31">
        <minTTC time="NA" position="NA" type="NA" value="NA" speed="NA"/>
        <maxDRAC time="141.00" position="5.0,6.0" type="2" value="0.50" speed="3.0"/>
        <PET time="142.00" position="5.0,6.0" type="9" value="{invalid}" speed="3.0"/>
    </conflict>
    <conflict begin="118.00" end="136.00" ego="bg20" foe="ego">
        <minTTC time="122.00" position="620.48,560.62" type="3" value="1.77" speed="0.00"/>
        <maxDRAC time="122.00" position="620.48,560.62" type="3" value="3.21" speed="0.00"/>
        <PET time="NA" position="NA" type="NA" value="NA" speed="NA"/>
    </conflict>
    <conflict begin="90.00" end="142.00" ego="bg20" foe="bg24">
        <minTTC time="112.00" position="620.48,560.62" type="3" value="0.10" speed="0.00"/>
        <maxDRAC time="110.00" position="620.50,560.64" type="3" value="9.41" speed="0.09"/>
        <PET time="NA" position="NA" type="NA" value="NA" speed="NA"/>
    </conflict>
</SSMLog>
""".replace("{invalid}", INVALID)


def test_conflicts_of_the_ego_only_and_the_worst_of_each_measure(tmp_path):
    path = tmp_path / "ssm.xml"
    path.write_text(LOG)
    m = read_safety_measures(path, "ego")
    # the third's PET of -DBL_MAX (SUMO's "invalid") is no measure, let alone a serious
    # one; the fourth is bg20's own log of its encounter with the ego (counted once, by
    # the ego's device), the fifth is between two other vehicles
    assert m.conflicts == 3
    assert m.serious_conflicts == 1  # PET 0.6 s; TTC 1.77 s is above 1.5 s
    assert m.ttc_conflicts == 0
    assert m.min_ttc_s == pytest.approx(1.77)
    assert m.min_pet_s == pytest.approx(0.60)
    assert m.max_drac_mps2 == pytest.approx(3.21)


def test_no_output_means_no_conflicts(tmp_path):
    m = read_safety_measures(tmp_path / "missing.xml", "ego")
    assert (m.conflicts, m.serious_conflicts, m.ttc_conflicts, m.min_ttc_s) == (0, 0, 0, None)


def test_a_ttc_under_the_threshold_counts_as_serious_and_as_a_ttc_conflict(tmp_path):
    path = tmp_path / "ssm.xml"
    path.write_text(LOG.replace('type="2" value="1.77"', 'type="2" value="1.20"', 1))
    m = read_safety_measures(path, "ego")
    assert (m.conflicts, m.serious_conflicts, m.ttc_conflicts) == (3, 2, 1)
    assert m.min_ttc_s == pytest.approx(1.20)
