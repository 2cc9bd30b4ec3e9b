<tlLogics>
<tlLogic id="d1" type="static" programID="0" offset="0">
        <phase duration="41" state="rrrGGGGGg" />
        <phase duration="3" state="rrryyyyyy" />
        <phase duration="2" state="rrrrrrrrr" />
        <phase duration="40" state="GGGGrrrrr" />
        <phase duration="3" state="yyyyrrrrr" />
        <phase duration="1" state="rrrrrrrrr" />
    </tlLogic>
<tlLogic id="d10" type="static" programID="0" offset="0">
        <phase duration="40" state="rrrrrGGgGGG" />
        <phase duration="3" state="rrrrryyyyyy" />
        <phase duration="1" state="rrrrrrrrrrr" />
        <phase duration="40" state="GGGGGrrrrrr" />
        <phase duration="3" state="yyyyyrrrrrr" />
        <phase duration="3" state="rrrrrrrrrrr" />
    </tlLogic>
<tlLogic id="d11" type="static" programID="0" offset="0">
        <phase duration="40" state="GGGrrrrrGGg" />
        <phase duration="3" state="yyyrrrrryyy" />
        <phase duration="1" state="rrrrrrrrrrr" />
        <phase duration="40" state="rrrGGGGGrrr" />
        <phase duration="3" state="rrryyyyyrrr" />
        <phase duration="3" state="rrrrrrrrrrr" />
    </tlLogic>
<tlLogic id="d12" type="static" programID="0" offset="0">
        <phase duration="40" state="GGGrrrrrGGg" />
        <phase duration="3" state="yyyrrrrryyy" />
        <phase duration="1" state="rrrrrrrrrrr" />
        <phase duration="40" state="rrrGGGGGrrr" />
        <phase duration="3" state="rrryyyyyrrr" />
        <phase duration="3" state="rrrrrrrrrrr" />
    </tlLogic>
<tlLogic id="d13" type="static" programID="0" offset="0">
        <phase duration="40" state="GGgGGGrrrrr" />
        <phase duration="3" state="yyyyyyrrrrr" />
        <phase duration="1" state="rrrrrrrrrrr" />
        <phase duration="40" state="rrrrrrGGGGG" />
        <phase duration="3" state="rrrrrryyyyy" />
        <phase duration="3" state="rrrrrrrrrrr" />
    </tlLogic>
<tlLogic id="d14" type="static" programID="0" offset="0">
        <phase duration="40" state="rrrrrGGgGGG" />
        <phase duration="3" state="rrrrryyyyyy" />
        <phase duration="1" state="rrrrrrrrrrr" />
        <phase duration="40" state="GGGGGrrrrrr" />
        <phase duration="3" state="yyyyyrrrrrr" />
        <phase duration="3" state="rrrrrrrrrrr" />
    </tlLogic>
<tlLogic id="d15" type="static" programID="0" offset="0">
        <phase duration="40" state="GGGrrrrrGGg" />
        <phase duration="3" state="yyyrrrrryyy" />
        <phase duration="1" state="rrrrrrrrrrr" />
        <phase duration="40" state="rrrGGGGGrrr" />
        <phase duration="3" state="rrryyyyyrrr" />
        <phase duration="3" state="rrrrrrrrrrr" />
    </tlLogic>
<tlLogic id="d16" type="static" programID="0" offset="0">
        <phase duration="41" state="GGGGGgrr" />
        <phase duration="3" state="yyyyyyrr" />
        <phase duration="2" state="rrrrrrrr" />
        <phase duration="40" state="GrrrrrGG" />
        <phase duration="3" state="yrrrrryy" />
        <phase duration="1" state="rrrrrrrr" />
    </tlLogic>
<tlLogic id="d2" type="static" programID="0" offset="0">
        <phase duration="40" state="rrrrrGGgGGG" />
        <phase duration="3" state="rrrrryyyyyy" />
        <phase duration="1" state="rrrrrrrrrrr" />
        <phase duration="40" state="GGGGGrrrrrr" />
        <phase duration="3" state="yyyyyrrrrrr" />
        <phase duration="3" state="rrrrrrrrrrr" />
    </tlLogic>
<tlLogic id="d3" type="static" programID="0" offset="0">
        <phase duration="40" state="GGGrrrrrGGg" />
        <phase duration="3" state="yyyrrrrryyy" />
        <phase duration="1" state="rrrrrrrrrrr" />
        <phase duration="40" state="rrrGGGGGrrr" />
        <phase duration="3" state="rrryyyyyrrr" />
        <phase duration="3" state="rrrrrrrrrrr" />
    </tlLogic>
<tlLogic id="d4" type="static" programID="0" offset="0">
        <phase duration="40" state="GGGrrrrrGGg" />
        <phase duration="3" state="yyyrrrrryyy" />
        <phase duration="1" state="rrrrrrrrrrr" />
        <phase duration="40" state="rrrGGGGGrrr" />
        <phase duration="3" state="rrryyyyyrrr" />
        <phase duration="3" state="rrrrrrrrrrr" />
    </tlLogic>
<tlLogic id="d5" type="static" programID="0" offset="0">
        <phase duration="40" state="GGgGGGrrrrr" />
        <phase duration="3" state="yyyyyyrrrrr" />
        <phase duration="1" state="rrrrrrrrrrr" />
        <phase duration="40" state="rrrrrrGGGGG" />
        <phase duration="3" state="rrrrrryyyyy" />
        <phase duration="3" state="rrrrrrrrrrr" />
    </tlLogic>
<tlLogic id="d6" type="static" programID="0" offset="0">
        <phase duration="40" state="rrrrrGGgGGG" />
        <phase duration="3" state="rrrrryyyyyy" />
        <phase duration="1" state="rrrrrrrrrrr" />
        <phase duration="40" state="GGGGGrrrrrr" />
        <phase duration="3" state="yyyyyrrrrrr" />
        <phase duration="3" state="rrrrrrrrrrr" />
    </tlLogic>
<tlLogic id="d7" type="static" programID="0" offset="0">
        <phase duration="40" state="GGGrrrrrGGg" />
        <phase duration="3" state="yyyrrrrryyy" />
        <phase duration="1" state="rrrrrrrrrrr" />
        <phase duration="40" state="rrrGGGGGrrr" />
        <phase duration="3" state="rrryyyyyrrr" />
        <phase duration="3" state="rrrrrrrrrrr" />
    </tlLogic>
<tlLogic id="d8" type="static" programID="0" offset="0">
        <phase duration="40" state="GGGrrrrrGGg" />
        <phase duration="3" state="yyyrrrrryyy" />
        <phase duration="1" state="rrrrrrrrrrr" />
        <phase duration="40" state="rrrGGGGGrrr" />
        <phase duration="3" state="rrryyyyyrrr" />
        <phase duration="3" state="rrrrrrrrrrr" />
    </tlLogic>
<tlLogic id="d9" type="static" programID="0" offset="0">
        <phase duration="41" state="rrrrGGGGgrrrrGGGGg" />
        <phase duration="3" state="rrrryyyyyrrrryyyyy" />
        <phase duration="1" state="rrrrrrrrrrrrrrrrrr" />
        <phase duration="40" state="GGGgrrrrrGGGgrrrrr" />
        <phase duration="3" state="yyyyrrrrryyyyrrrrr" />
        <phase duration="2" state="rrrrrrrrrrrrrrrrrr" />
    </tlLogic>
<tlLogic id="g0_0" type="static" programID="0" offset="0">
        <phase duration="90" state="GGGG" />
    </tlLogic>
<tlLogic id="g0_1" type="static" programID="0" offset="38">
        <phase duration="41" state="GGrrrGG" />
        <phase duration="3" state="yyrrryy" />
        <phase duration="2" state="rrrrrrr" />
        <phase duration="40" state="rrGGGrr" />
        <phase duration="3" state="rryyyrr" />
        <phase duration="1" state="rrrrrrr" />
    </tlLogic>
<tlLogic id="g0_2" type="static" programID="0" offset="0">
        <phase duration="85" state="GGggGGG" />
        <phase duration="3" state="yyyyyyy" />
        <phase duration="2" state="rrrrrrr" />
    </tlLogic>
<tlLogic id="g0_3" type="static" programID="0" offset="38">
        <phase duration="41" state="GGrrrGG" />
        <phase duration="3" state="yyrrryy" />
        <phase duration="2" state="rrrrrrr" />
        <phase duration="40" state="rrGGGrr" />
        <phase duration="3" state="rryyyrr" />
        <phase duration="1" state="rrrrrrr" />
    </tlLogic>
<tlLogic id="g0_4" type="static" programID="0" offset="0">
        <phase duration="40" state="GGggrrrGGG" />
        <phase duration="3" state="yyyyrrryyy" />
        <phase duration="3" state="rrrrrrrrrr" />
        <phase duration="40" state="rrrrGGGGrr" />
        <phase duration="3" state="rrrryyyyrr" />
        <phase duration="1" state="rrrrrrrrrr" />
    </tlLogic>
<tlLogic id="g0_5" type="static" programID="0" offset="38">
        <phase duration="41" state="GGrrrGG" />
        <phase duration="3" state="yyrrryy" />
        <phase duration="2" state="rrrrrrr" />
        <phase duration="40" state="rrGGGrr" />
        <phase duration="3" state="rryyyrr" />
        <phase duration="1" state="rrrrrrr" />
    </tlLogic>
<tlLogic id="g0_6" type="static" programID="0" offset="0">
        <phase duration="85" state="GGggGGG" />
        <phase duration="3" state="yyyyyyy" />
        <phase duration="2" state="rrrrrrr" />
    </tlLogic>
<tlLogic id="g0_7" type="static" programID="0" offset="38">
        <phase duration="41" state="GGrrrGG" />
        <phase duration="3" state="yyrrryy" />
        <phase duration="2" state="rrrrrrr" />
        <phase duration="40" state="rrGGGrr" />
        <phase duration="3" state="rryyyrr" />
        <phase duration="1" state="rrrrrrr" />
    </tlLogic>
<tlLogic id="g0_8" type="static" programID="0" offset="0">
        <phase duration="90" state="GGGG" />
    </tlLogic>
<tlLogic id="g1_0" type="static" programID="0" offset="16">
        <phase duration="41" state="rrrGGGG" />
        <phase duration="3" state="rrryyyy" />
        <phase duration="2" state="rrrrrrr" />
        <phase duration="40" state="GGGrrrr" />
        <phase duration="3" state="yyyrrrr" />
        <phase duration="1" state="rrrrrrr" />
    </tlLogic>
<tlLogic id="g1_1" type="static" programID="0" offset="22">
        <phase duration="40" state="GGGGrrrrr" />
        <phase duration="3" state="yyyyrrrrr" />
        <phase duration="2" state="rrrrrrrrr" />
        <phase duration="40" state="rrrrGGGGG" />
        <phase duration="3" state="rrrryyyyy" />
        <phase duration="2" state="rrrrrrrrr" />
    </tlLogic>
<tlLogic id="g1_2" type="static" programID="0" offset="16">
        <phase duration="40" state="GGGGGrrrr" />
        <phase duration="3" state="yyyyyrrrr" />
        <phase duration="2" state="rrrrrrrrr" />
        <phase duration="40" state="rrrrrGGGG" />
        <phase duration="3" state="rrrrryyyy" />
        <phase duration="2" state="rrrrrrrrr" />
    </tlLogic>
<tlLogic id="g1_3" type="static" programID="0" offset="22">
        <phase duration="40" state="GGGGrrrrr" />
        <phase duration="3" state="yyyyrrrrr" />
        <phase duration="2" state="rrrrrrrrr" />
        <phase duration="40" state="rrrrGGGGG" />
        <phase duration="3" state="rrrryyyyy" />
        <phase duration="2" state="rrrrrrrrr" />
    </tlLogic>
<tlLogic id="g1_4" type="static" programID="0" offset="16">
        <phase duration="41" state="rrrrrrGGGgGGGG" />
        <phase duration="3" state="rrrrrryyyyyyyy" />
        <phase duration="40" state="GGGGGGrrrrrrrr" />
        <phase duration="3" state="yyyyyyrrrrrrrr" />
        <phase duration="3" state="rrrrrrrrrrrrrr" />
    </tlLogic>
<tlLogic id="g1_5" type="static" programID="0" offset="22">
        <phase duration="40" state="GGGGrrrrr" />
        <phase duration="3" state="yyyyrrrrr" />
        <phase duration="2" state="rrrrrrrrr" />
        <phase duration="40" state="rrrrGGGGG" />
        <phase duration="3" state="rrrryyyyy" />
        <phase duration="2" state="rrrrrrrrr" />
    </tlLogic>
<tlLogic id="g1_6" type="static" programID="0" offset="16">
        <phase duration="40" state="GGGGGrrrr" />
        <phase duration="3" state="yyyyyrrrr" />
        <phase duration="2" state="rrrrrrrrr" />
        <phase duration="40" state="rrrrrGGGG" />
        <phase duration="3" state="rrrrryyyy" />
        <phase duration="2" state="rrrrrrrrr" />
    </tlLogic>
<tlLogic id="g1_7" type="static" programID="0" offset="22">
        <phase duration="40" state="GGGGrrrrr" />
        <phase duration="3" state="yyyyrrrrr" />
        <phase duration="2" state="rrrrrrrrr" />
        <phase duration="40" state="rrrrGGGGG" />
        <phase duration="3" state="rrrryyyyy" />
        <phase duration="2" state="rrrrrrrrr" />
    </tlLogic>
<tlLogic id="g1_8" type="static" programID="0" offset="16">
        <phase duration="85" state="GGggGGG" />
        <phase duration="3" state="yyyyyyy" />
        <phase duration="2" state="rrrrrrr" />
    </tlLogic>
<tlLogic id="g2_0" type="static" programID="0" offset="32">
        <phase duration="85" state="GGGGGgg" />
        <phase duration="3" state="yyyyyyy" />
        <phase duration="2" state="rrrrrrr" />
    </tlLogic>
<tlLogic id="g2_1" type="static" programID="0" offset="6">
        <phase duration="40" state="GGGGrrrrr" />
        <phase duration="3" state="yyyyrrrrr" />
        <phase duration="2" state="rrrrrrrrr" />
        <phase duration="40" state="rrrrGGGGG" />
        <phase duration="3" state="rrrryyyyy" />
        <phase duration="2" state="rrrrrrrrr" />
    </tlLogic>
<tlLogic id="g2_2" type="static" programID="0" offset="32">
        <phase duration="40" state="GGGGrrrrr" />
        <phase duration="3" state="yyyyrrrrr" />
        <phase duration="2" state="rrrrrrrrr" />
        <phase duration="40" state="rrrrGGGGG" />
        <phase duration="3" state="rrrryyyyy" />
        <phase duration="2" state="rrrrrrrrr" />
    </tlLogic>
<tlLogic id="g2_3" type="static" programID="0" offset="6">
        <phase duration="40" state="GGGGrrrrr" />
        <phase duration="3" state="yyyyrrrrr" />
        <phase duration="2" state="rrrrrrrrr" />
        <phase duration="40" state="rrrrGGGGG" />
        <phase duration="3" state="rrrryyyyy" />
        <phase duration="2" state="rrrrrrrrr" />
    </tlLogic>
<tlLogic id="g2_4" type="static" programID="0" offset="32">
        <phase duration="41" state="GGGGrrrrrrGGGg" />
        <phase duration="3" state="yyyyrrrrrryyyy" />
        <phase duration="40" state="rrrrGGGGGGrrrr" />
        <phase duration="3" state="rrrryyyyyyrrrr" />
        <phase duration="3" state="rrrrrrrrrrrrrr" />
    </tlLogic>
<tlLogic id="g2_5" type="static" programID="0" offset="6">
        <phase duration="40" state="GGGGrrrrr" />
        <phase duration="3" state="yyyyrrrrr" />
        <phase duration="2" state="rrrrrrrrr" />
        <phase duration="40" state="rrrrGGGGG" />
        <phase duration="3" state="rrrryyyyy" />
        <phase duration="2" state="rrrrrrrrr" />
    </tlLogic>
<tlLogic id="g2_6" type="static" programID="0" offset="32">
        <phase duration="40" state="GGGGrrrrr" />
        <phase duration="3" state="yyyyrrrrr" />
        <phase duration="2" state="rrrrrrrrr" />
        <phase duration="40" state="rrrrGGGGG" />
        <phase duration="3" state="rrrryyyyy" />
        <phase duration="2" state="rrrrrrrrr" />
    </tlLogic>
<tlLogic id="g2_7" type="static" programID="0" offset="6">
        <phase duration="40" state="GGGGrrrrr" />
        <phase duration="3" state="yyyyrrrrr" />
        <phase duration="2" state="rrrrrrrrr" />
        <phase duration="40" state="rrrrGGGGG" />
        <phase duration="3" state="rrrryyyyy" />
        <phase duration="2" state="rrrrrrrrr" />
    </tlLogic>
<tlLogic id="g2_8" type="static" programID="0" offset="32">
        <phase duration="41" state="GGrrrGG" />
        <phase duration="3" state="yyrrryy" />
        <phase duration="2" state="rrrrrrr" />
        <phase duration="40" state="rrGGGrr" />
        <phase duration="3" state="rryyyrr" />
        <phase duration="1" state="rrrrrrr" />
    </tlLogic>
<tlLogic id="g3_0" type="static" programID="0" offset="48">
        <phase duration="41" state="rrrGGGG" />
        <phase duration="3" state="rrryyyy" />
        <phase duration="2" state="rrrrrrr" />
        <phase duration="40" state="GGGrrrr" />
        <phase duration="3" state="yyyrrrr" />
        <phase duration="1" state="rrrrrrr" />
    </tlLogic>
<tlLogic id="g3_1" type="static" programID="0" offset="80">
        <phase duration="40" state="GGGGrrrrr" />
        <phase duration="3" state="yyyyrrrrr" />
        <phase duration="2" state="rrrrrrrrr" />
        <phase duration="40" state="rrrrGGGGG" />
        <phase duration="3" state="rrrryyyyy" />
        <phase duration="2" state="rrrrrrrrr" />
    </tlLogic>
<tlLogic id="g3_2" type="static" programID="0" offset="48">
        <phase duration="40" state="GGGGGrrrr" />
        <phase duration="3" state="yyyyyrrrr" />
        <phase duration="2" state="rrrrrrrrr" />
        <phase duration="40" state="rrrrrGGGG" />
        <phase duration="3" state="rrrrryyyy" />
        <phase duration="2" state="rrrrrrrrr" />
    </tlLogic>
<tlLogic id="g3_3" type="static" programID="0" offset="80">
        <phase duration="40" state="GGGGrrrrr" />
        <phase duration="3" state="yyyyrrrrr" />
        <phase duration="2" state="rrrrrrrrr" />
        <phase duration="40" state="rrrrGGGGG" />
        <phase duration="3" state="rrrryyyyy" />
        <phase duration="2" state="rrrrrrrrr" />
    </tlLogic>
<tlLogic id="g3_4" type="static" programID="0" offset="48">
        <phase duration="41" state="rrrrrrGGGgGGGG" />
        <phase duration="3" state="rrrrrryyyyyyyy" />
        <phase duration="40" state="GGGGGGrrrrrrrr" />
        <phase duration="3" state="yyyyyyrrrrrrrr" />
        <phase duration="3" state="rrrrrrrrrrrrrr" />
    </tlLogic>
<tlLogic id="g3_5" type="static" programID="0" offset="80">
        <phase duration="40" state="GGGGrrrrr" />
        <phase duration="3" state="yyyyrrrrr" />
        <phase duration="2" state="rrrrrrrrr" />
        <phase duration="40" state="rrrrGGGGG" />
        <phase duration="3" state="rrrryyyyy" />
        <phase duration="2" state="rrrrrrrrr" />
    </tlLogic>
<tlLogic id="g3_6" type="static" programID="0" offset="48">
        <phase duration="40" state="GGGGGrrrr" />
        <phase duration="3" state="yyyyyrrrr" />
        <phase duration="2" state="rrrrrrrrr" />
        <phase duration="40" state="rrrrrGGGG" />
        <phase duration="3" state="rrrrryyyy" />
        <phase duration="2" state="rrrrrrrrr" />
    </tlLogic>
<tlLogic id="g3_7" type="static" programID="0" offset="80">
        <phase duration="40" state="GGGGrrrrr" />
        <phase duration="3" state="yyyyrrrrr" />
        <phase duration="2" state="rrrrrrrrr" />
        <phase duration="40" state="rrrrGGGGG" />
        <phase duration="3" state="rrrryyyyy" />
        <phase duration="2" state="rrrrrrrrr" />
    </tlLogic>
<tlLogic id="g3_8" type="static" programID="0" offset="48">
        <phase duration="85" state="GGggGGG" />
        <phase duration="3" state="yyyyyyy" />
        <phase duration="2" state="rrrrrrr" />
    </tlLogic>
<tlLogic id="g4_0" type="static" programID="0" offset="64">
        <phase duration="85" state="GGGGGgg" />
        <phase duration="3" state="yyyyyyy" />
        <phase duration="2" state="rrrrrrr" />
    </tlLogic>
<tlLogic id="g4_1" type="static" programID="0" offset="64">
        <phase duration="40" state="GGGGrrrrr" />
        <phase duration="3" state="yyyyrrrrr" />
        <phase duration="2" state="rrrrrrrrr" />
        <phase duration="40" state="rrrrGGGGG" />
        <phase duration="3" state="rrrryyyyy" />
        <phase duration="2" state="rrrrrrrrr" />
    </tlLogic>
<tlLogic id="g4_2" type="static" programID="0" offset="64">
        <phase duration="40" state="GGGGrrrrr" />
        <phase duration="3" state="yyyyrrrrr" />
        <phase duration="2" state="rrrrrrrrr" />
        <phase duration="40" state="rrrrGGGGG" />
        <phase duration="3" state="rrrryyyyy" />
        <phase duration="2" state="rrrrrrrrr" />
    </tlLogic>
<tlLogic id="g4_3" type="static" programID="0" offset="64">
        <phase duration="40" state="GGGGrrrrr" />
        <phase duration="3" state="yyyyrrrrr" />
        <phase duration="2" state="rrrrrrrrr" />
        <phase duration="40" state="rrrrGGGGG" />
        <phase duration="3" state="rrrryyyyy" />
        <phase duration="2" state="rrrrrrrrr" />
    </tlLogic>
<tlLogic id="g4_4" type="static" programID="0" offset="64">
        <phase duration="41" state="GGGGrrrrrrGGGg" />
        <phase duration="3" state="yyyyrrrrrryyyy" />
        <phase duration="40" state="rrrrGGGGGGrrrr" />
        <phase duration="3" state="rrrryyyyyyrrrr" />
        <phase duration="3" state="rrrrrrrrrrrrrr" />
    </tlLogic>
<tlLogic id="g4_5" type="static" programID="0" offset="64">
        <phase duration="40" state="GGGGrrrrr" />
        <phase duration="3" state="yyyyrrrrr" />
        <phase duration="2" state="rrrrrrrrr" />
        <phase duration="40" state="rrrrGGGGG" />
        <phase duration="3" state="rrrryyyyy" />
        <phase duration="2" state="rrrrrrrrr" />
    </tlLogic>
<tlLogic id="g4_6" type="static" programID="0" offset="64">
        <phase duration="40" state="GGGGrrrrr" />
        <phase duration="3" state="yyyyrrrrr" />
        <phase duration="2" state="rrrrrrrrr" />
        <phase duration="40" state="rrrrGGGGG" />
        <phase duration="3" state="rrrryyyyy" />
        <phase duration="2" state="rrrrrrrrr" />
    </tlLogic>
<tlLogic id="g4_7" type="static" programID="0" offset="64">
        <phase duration="40" state="GGGGrrrrr" />
        <phase duration="3" state="yyyyrrrrr" />
        <phase duration="2" state="rrrrrrrrr" />
        <phase duration="40" state="rrrrGGGGG" />
        <phase duration="3" state="rrrryyyyy" />
        <phase duration="2" state="rrrrrrrrr" />
    </tlLogic>
<tlLogic id="g4_8" type="static" programID="0" offset="64">
        <phase duration="41" state="GGrrrGG" />
        <phase duration="3" state="yyrrryy" />
        <phase duration="2" state="rrrrrrr" />
        <phase duration="40" state="rrGGGrr" />
        <phase duration="3" state="rryyyrr" />
        <phase duration="1" state="rrrrrrr" />
    </tlLogic>
<tlLogic id="g5_0" type="static" programID="0" offset="80">
        <phase duration="41" state="rrrGGGG" />
        <phase duration="3" state="rrryyyy" />
        <phase duration="2" state="rrrrrrr" />
        <phase duration="40" state="GGGrrrr" />
        <phase duration="3" state="yyyrrrr" />
        <phase duration="1" state="rrrrrrr" />
    </tlLogic>
<tlLogic id="g5_1" type="static" programID="0" offset="48">
        <phase duration="40" state="GGGGrrrrr" />
        <phase duration="3" state="yyyyrrrrr" />
        <phase duration="2" state="rrrrrrrrr" />
        <phase duration="40" state="rrrrGGGGG" />
        <phase duration="3" state="rrrryyyyy" />
        <phase duration="2" state="rrrrrrrrr" />
    </tlLogic>
<tlLogic id="g5_2" type="static" programID="0" offset="80">
        <phase duration="40" state="GGGGGrrrr" />
        <phase duration="3" state="yyyyyrrrr" />
        <phase duration="2" state="rrrrrrrrr" />
        <phase duration="40" state="rrrrrGGGG" />
        <phase duration="3" state="rrrrryyyy" />
        <phase duration="2" state="rrrrrrrrr" />
    </tlLogic>
<tlLogic id="g5_3" type="static" programID="0" offset="48">
        <phase duration="40" state="GGGGrrrrr" />
        <phase duration="3" state="yyyyrrrrr" />
        <phase duration="2" state="rrrrrrrrr" />
        <phase duration="40" state="rrrrGGGGG" />
        <phase duration="3" state="rrrryyyyy" />
        <phase duration="2" state="rrrrrrrrr" />
    </tlLogic>
<tlLogic id="g5_4" type="static" programID="0" offset="80">
        <phase duration="41" state="rrrrrrGGGgGGGG" />
        <phase duration="3" state="rrrrrryyyyyyyy" />
        <phase duration="40" state="GGGGGGrrrrrrrr" />
        <phase duration="3" state="yyyyyyrrrrrrrr" />
        <phase duration="3" state="rrrrrrrrrrrrrr" />
    </tlLogic>
<tlLogic id="g5_5" type="static" programID="0" offset="48">
        <phase duration="40" state="GGGGrrrrr" />
        <phase duration="3" state="yyyyrrrrr" />
        <phase duration="2" state="rrrrrrrrr" />
        <phase duration="40" state="rrrrGGGGG" />
        <phase duration="3" state="rrrryyyyy" />
        <phase duration="2" state="rrrrrrrrr" />
    </tlLogic>
<tlLogic id="g5_6" type="static" programID="0" offset="80">
        <phase duration="40" state="GGGGGrrrr" />
        <phase duration="3" state="yyyyyrrrr" />
        <phase duration="2" state="rrrrrrrrr" />
        <phase duration="40" state="rrrrrGGGG" />
        <phase duration="3" state="rrrrryyyy" />
        <phase duration="2" state="rrrrrrrrr" />
    </tlLogic>
<tlLogic id="g5_7" type="static" programID="0" offset="48">
        <phase duration="40" state="GGGGrrrrr" />
        <phase duration="3" state="yyyyrrrrr" />
        <phase duration="2" state="rrrrrrrrr" />
        <phase duration="40" state="rrrrGGGGG" />
        <phase duration="3" state="rrrryyyyy" />
        <phase duration="2" state="rrrrrrrrr" />
    </tlLogic>
<tlLogic id="g5_8" type="static" programID="0" offset="80">
        <phase duration="85" state="GGggGGG" />
        <phase duration="3" state="yyyyyyy" />
        <phase duration="2" state="rrrrrrr" />
    </tlLogic>
<tlLogic id="g6_0" type="static" programID="0" offset="6">
        <phase duration="85" state="GGGGGgg" />
        <phase duration="3" state="yyyyyyy" />
        <phase duration="2" state="rrrrrrr" />
    </tlLogic>
<tlLogic id="g6_1" type="static" programID="0" offset="32">
        <phase duration="40" state="GGGGrrrrr" />
        <phase duration="3" state="yyyyrrrrr" />
        <phase duration="2" state="rrrrrrrrr" />
        <phase duration="40" state="rrrrGGGGG" />
        <phase duration="3" state="rrrryyyyy" />
        <phase duration="2" state="rrrrrrrrr" />
    </tlLogic>
<tlLogic id="g6_2" type="static" programID="0" offset="6">
        <phase duration="40" state="GGGGrrrrr" />
        <phase duration="3" state="yyyyrrrrr" />
        <phase duration="2" state="rrrrrrrrr" />
        <phase duration="40" state="rrrrGGGGG" />
        <phase duration="3" state="rrrryyyyy" />
        <phase duration="2" state="rrrrrrrrr" />
    </tlLogic>
<tlLogic id="g6_3" type="static" programID="0" offset="32">
        <phase duration="40" state="GGGGrrrrr" />
        <phase duration="3" state="yyyyrrrrr" />
        <phase duration="2" state="rrrrrrrrr" />
        <phase duration="40" state="rrrrGGGGG" />
        <phase duration="3" state="rrrryyyyy" />
        <phase duration="2" state="rrrrrrrrr" />
    </tlLogic>
<tlLogic id="g6_4" type="static" programID="0" offset="6">
        <phase duration="41" state="GGGGrrrrrrGGGg" />
        <phase duration="3" state="yyyyrrrrrryyyy" />
        <phase duration="40" state="rrrrGGGGGGrrrr" />
        <phase duration="3" state="rrrryyyyyyrrrr" />
        <phase duration="3" state="rrrrrrrrrrrrrr" />
    </tlLogic>
<tlLogic id="g6_5" type="static" programID="0" offset="32">
        <phase duration="40" state="GGGGrrrrr" />
        <phase duration="3" state="yyyyrrrrr" />
        <phase duration="2" state="rrrrrrrrr" />
        <phase duration="40" state="rrrrGGGGG" />
        <phase duration="3" state="rrrryyyyy" />
        <phase duration="2" state="rrrrrrrrr" />
    </tlLogic>
<tlLogic id="g6_6" type="static" programID="0" offset="6">
        <phase duration="40" state="GGGGrrrrr" />
        <phase duration="3" state="yyyyrrrrr" />
        <phase duration="2" state="rrrrrrrrr" />
        <phase duration="40" state="rrrrGGGGG" />
        <phase duration="3" state="rrrryyyyy" />
        <phase duration="2" state="rrrrrrrrr" />
    </tlLogic>
<tlLogic id="g6_7" type="static" programID="0" offset="32">
        <phase duration="40" state="GGGGrrrrr" />
        <phase duration="3" state="yyyyrrrrr" />
        <phase duration="2" state="rrrrrrrrr" />
        <phase duration="40" state="rrrrGGGGG" />
        <phase duration="3" state="rrrryyyyy" />
        <phase duration="2" state="rrrrrrrrr" />
    </tlLogic>
<tlLogic id="g6_8" type="static" programID="0" offset="6">
        <phase duration="41" state="GGrrrGG" />
        <phase duration="3" state="yyrrryy" />
        <phase duration="2" state="rrrrrrr" />
        <phase duration="40" state="rrGGGrr" />
        <phase duration="3" state="rryyyrr" />
        <phase duration="1" state="rrrrrrr" />
    </tlLogic>
<tlLogic id="g7_0" type="static" programID="0" offset="22">
        <phase duration="41" state="rrrGGGG" />
        <phase duration="3" state="rrryyyy" />
        <phase duration="2" state="rrrrrrr" />
        <phase duration="40" state="GGGrrrr" />
        <phase duration="3" state="yyyrrrr" />
        <phase duration="1" state="rrrrrrr" />
    </tlLogic>
<tlLogic id="g7_1" type="static" programID="0" offset="16">
        <phase duration="40" state="GGGGrrrrr" />
        <phase duration="3" state="yyyyrrrrr" />
        <phase duration="2" state="rrrrrrrrr" />
        <phase duration="40" state="rrrrGGGGG" />
        <phase duration="3" state="rrrryyyyy" />
        <phase duration="2" state="rrrrrrrrr" />
    </tlLogic>
<tlLogic id="g7_2" type="static" programID="0" offset="22">
        <phase duration="40" state="GGGGGrrrr" />
        <phase duration="3" state="yyyyyrrrr" />
        <phase duration="2" state="rrrrrrrrr" />
        <phase duration="40" state="rrrrrGGGG" />
        <phase duration="3" state="rrrrryyyy" />
        <phase duration="2" state="rrrrrrrrr" />
    </tlLogic>
<tlLogic id="g7_3" type="static" programID="0" offset="16">
        <phase duration="40" state="GGGGrrrrr" />
        <phase duration="3" state="yyyyrrrrr" />
        <phase duration="2" state="rrrrrrrrr" />
        <phase duration="40" state="rrrrGGGGG" />
        <phase duration="3" state="rrrryyyyy" />
        <phase duration="2" state="rrrrrrrrr" />
    </tlLogic>
<tlLogic id="g7_4" type="static" programID="0" offset="22">
        <phase duration="41" state="rrrrrrGGGgGGGG" />
        <phase duration="3" state="rrrrrryyyyyyyy" />
        <phase duration="40" state="GGGGGGrrrrrrrr" />
        <phase duration="3" state="yyyyyyrrrrrrrr" />
        <phase duration="3" state="rrrrrrrrrrrrrr" />
    </tlLogic>
<tlLogic id="g7_5" type="static" programID="0" offset="16">
        <phase duration="40" state="GGGGrrrrr" />
        <phase duration="3" state="yyyyrrrrr" />
        <phase duration="2" state="rrrrrrrrr" />
        <phase duration="40" state="rrrrGGGGG" />
        <phase duration="3" state="rrrryyyyy" />
        <phase duration="2" state="rrrrrrrrr" />
    </tlLogic>
<tlLogic id="g7_6" type="static" programID="0" offset="22">
        <phase duration="40" state="GGGGGrrrr" />
        <phase duration="3" state="yyyyyrrrr" />
        <phase duration="2" state="rrrrrrrrr" />
        <phase duration="40" state="rrrrrGGGG" />
        <phase duration="3" state="rrrrryyyy" />
        <phase duration="2" state="rrrrrrrrr" />
    </tlLogic>
<tlLogic id="g7_7" type="static" programID="0" offset="16">
        <phase duration="40" state="GGGGrrrrr" />
        <phase duration="3" state="yyyyrrrrr" />
        <phase duration="2" state="rrrrrrrrr" />
        <phase duration="40" state="rrrrGGGGG" />
        <phase duration="3" state="rrrryyyyy" />
        <phase duration="2" state="rrrrrrrrr" />
    </tlLogic>
<tlLogic id="g7_8" type="static" programID="0" offset="22">
        <phase duration="85" state="GGggGGG" />
        <phase duration="3" state="yyyyyyy" />
        <phase duration="2" state="rrrrrrr" />
    </tlLogic>
<tlLogic id="g8_0" type="static" programID="0" offset="38">
        <phase duration="90" state="GGGG" />
    </tlLogic>
<tlLogic id="g8_1" type="static" programID="0" offset="0">
        <phase duration="85" state="GGGGGgg" />
        <phase duration="3" state="yyyyyyy" />
        <phase duration="2" state="rrrrrrr" />
    </tlLogic>
<tlLogic id="g8_2" type="static" programID="0" offset="38">
        <phase duration="41" state="GGGGrrr" />
        <phase duration="3" state="yyyyrrr" />
        <phase duration="2" state="rrrrrrr" />
        <phase duration="40" state="rrrrGGG" />
        <phase duration="3" state="rrrryyy" />
        <phase duration="1" state="rrrrrrr" />
    </tlLogic>
<tlLogic id="g8_3" type="static" programID="0" offset="0">
        <phase duration="85" state="GGGGGgg" />
        <phase duration="3" state="yyyyyyy" />
        <phase duration="2" state="rrrrrrr" />
    </tlLogic>
<tlLogic id="g8_4" type="static" programID="0" offset="38">
        <phase duration="40" state="GGGGGggrrr" />
        <phase duration="3" state="yyyyyyyrrr" />
        <phase duration="3" state="rrrrrrrrrr" />
        <phase duration="40" state="GrrrrrrGGG" />
        <phase duration="3" state="yrrrrrryyy" />
        <phase duration="1" state="rrrrrrrrrr" />
    </tlLogic>
<tlLogic id="g8_5" type="static" programID="0" offset="0">
        <phase duration="85" state="GGGGGgg" />
        <phase duration="3" state="yyyyyyy" />
        <phase duration="2" state="rrrrrrr" />
    </tlLogic>
<tlLogic id="g8_6" type="static" programID="0" offset="38">
        <phase duration="41" state="GGGGrrr" />
        <phase duration="3" state="yyyyrrr" />
        <phase duration="2" state="rrrrrrr" />
        <phase duration="40" state="rrrrGGG" />
        <phase duration="3" state="rrrryyy" />
        <phase duration="1" state="rrrrrrr" />
    </tlLogic>
<tlLogic id="g8_7" type="static" programID="0" offset="0">
        <phase duration="85" state="GGGGGgg" />
        <phase duration="3" state="yyyyyyy" />
        <phase duration="2" state="rrrrrrr" />
    </tlLogic>
<tlLogic id="g8_8" type="static" programID="0" offset="38">
        <phase duration="90" state="GGGG" />
    </tlLogic>
</tlLogics>