begin_version
3
end_version
begin_metric
0
end_metric
192
begin_variable
var0
-1
2
Atom o890()
NegatedAtom o890()
end_variable
begin_variable
var1
-1
2
Atom o664()
NegatedAtom o664()
end_variable
begin_variable
var2
-1
2
Atom o460()
NegatedAtom o460()
end_variable
begin_variable
var3
-1
2
Atom o461()
NegatedAtom o461()
end_variable
begin_variable
var4
-1
2
Atom o4190()
NegatedAtom o4190()
end_variable
begin_variable
var5
-1
2
Atom o4191()
NegatedAtom o4191()
end_variable
begin_variable
var6
-1
2
Atom o376()
NegatedAtom o376()
end_variable
begin_variable
var7
-1
2
Atom o340()
NegatedAtom o340()
end_variable
begin_variable
var8
-1
2
Atom o341()
NegatedAtom o341()
end_variable
begin_variable
var9
-1
2
Atom o342()
NegatedAtom o342()
end_variable
begin_variable
var10
-1
2
Atom o3329()
NegatedAtom o3329()
end_variable
begin_variable
var11
-1
2
Atom o3072()
NegatedAtom o3072()
end_variable
begin_variable
var12
-1
2
Atom o294()
NegatedAtom o294()
end_variable
begin_variable
var13
-1
2
Atom o295()
NegatedAtom o295()
end_variable
begin_variable
var14
-1
2
Atom o2712()
NegatedAtom o2712()
end_variable
begin_variable
var15
-1
2
Atom o3074()
NegatedAtom o3074()
end_variable
begin_variable
var16
-1
2
Atom o3082()
NegatedAtom o3082()
end_variable
begin_variable
var17
-1
2
Atom o3075()
NegatedAtom o3075()
end_variable
begin_variable
var18
-1
2
Atom o3080()
NegatedAtom o3080()
end_variable
begin_variable
var19
-1
2
Atom o3077()
NegatedAtom o3077()
end_variable
begin_variable
var20
-1
2
Atom o3083()
NegatedAtom o3083()
end_variable
begin_variable
var21
-1
2
Atom o3079()
NegatedAtom o3079()
end_variable
begin_variable
var22
-1
2
Atom o2367()
NegatedAtom o2367()
end_variable
begin_variable
var23
-1
2
Atom o3078()
NegatedAtom o3078()
end_variable
begin_variable
var24
-1
2
Atom o2324()
NegatedAtom o2324()
end_variable
begin_variable
var25
-1
2
Atom o2325()
NegatedAtom o2325()
end_variable
begin_variable
var26
-1
2
Atom o2326()
NegatedAtom o2326()
end_variable
begin_variable
var27
-1
2
Atom o76()
NegatedAtom o76()
end_variable
begin_variable
var28
-1
2
Atom o2328()
NegatedAtom o2328()
end_variable
begin_variable
var29
-1
2
Atom o2327()
NegatedAtom o2327()
end_variable
begin_variable
var30
-1
2
Atom o2329()
NegatedAtom o2329()
end_variable
begin_variable
var31
-1
2
Atom o2330()
NegatedAtom o2330()
end_variable
begin_variable
var32
-1
2
Atom o1531()
NegatedAtom o1531()
end_variable
begin_variable
var33
-1
2
Atom o1517()
NegatedAtom o1517()
end_variable
begin_variable
var34
-1
2
Atom o142()
NegatedAtom o142()
end_variable
begin_variable
var35
-1
2
Atom o145()
NegatedAtom o145()
end_variable
begin_variable
var36
-1
2
Atom o146()
NegatedAtom o146()
end_variable
begin_variable
var37
-1
2
Atom o1493()
NegatedAtom o1493()
end_variable
begin_variable
var38
-1
2
Atom o2992()
NegatedAtom o2992()
end_variable
begin_variable
var39
-1
2
Atom o2991()
NegatedAtom o2991()
end_variable
begin_variable
var40
-1
2
Atom o2028()
NegatedAtom o2028()
end_variable
begin_variable
var41
-1
2
Atom o1492()
NegatedAtom o1492()
end_variable
begin_variable
var42
-1
2
Atom o2026()
NegatedAtom o2026()
end_variable
begin_variable
var43
-1
2
Atom o2029()
NegatedAtom o2029()
end_variable
begin_variable
var44
-1
2
Atom o1289()
NegatedAtom o1289()
end_variable
begin_variable
var45
-1
2
Atom o1288()
NegatedAtom o1288()
end_variable
begin_variable
var46
-1
2
Atom o3273()
NegatedAtom o3273()
end_variable
begin_variable
var47
-1
2
Atom o3275()
NegatedAtom o3275()
end_variable
begin_variable
var48
-1
2
Atom o3277()
NegatedAtom o3277()
end_variable
begin_variable
var49
-1
2
Atom o3276()
NegatedAtom o3276()
end_variable
begin_variable
var50
-1
2
Atom o3278()
NegatedAtom o3278()
end_variable
begin_variable
var51
-1
2
Atom o3280()
NegatedAtom o3280()
end_variable
begin_variable
var52
-1
2
Atom o1029()
NegatedAtom o1029()
end_variable
begin_variable
var53
-1
2
Atom o1025()
NegatedAtom o1025()
end_variable
begin_variable
var54
-1
2
Atom o3180()
NegatedAtom o3180()
end_variable
begin_variable
var55
-1
2
Atom o3184()
NegatedAtom o3184()
end_variable
begin_variable
var56
-1
2
Atom o891()
NegatedAtom o891()
end_variable
begin_variable
var57
-1
2
Atom o3181()
NegatedAtom o3181()
end_variable
begin_variable
var58
-1
2
Atom o3182()
NegatedAtom o3182()
end_variable
begin_variable
var59
-1
2
Atom o108()
NegatedAtom o108()
end_variable
begin_variable
var60
-1
2
Atom o110()
NegatedAtom o110()
end_variable
begin_variable
var61
-1
2
Atom o1020()
NegatedAtom o1020()
end_variable
begin_variable
var62
-1
2
Atom o1023()
NegatedAtom o1023()
end_variable
begin_variable
var63
-1
2
Atom o1031()
NegatedAtom o1031()
end_variable
begin_variable
var64
-1
2
Atom o1034()
NegatedAtom o1034()
end_variable
begin_variable
var65
-1
2
Atom o1026()
NegatedAtom o1026()
end_variable
begin_variable
var66
-1
2
Atom o1518()
NegatedAtom o1518()
end_variable
begin_variable
var67
-1
2
Atom o3290()
NegatedAtom o3290()
end_variable
begin_variable
var68
-1
2
Atom o3291()
NegatedAtom o3291()
end_variable
begin_variable
var69
-1
2
Atom o112()
NegatedAtom o112()
end_variable
begin_variable
var70
-1
2
Atom o111()
NegatedAtom o111()
end_variable
begin_variable
var71
-1
2
Atom o2091()
NegatedAtom o2091()
end_variable
begin_variable
var72
-1
2
Atom o2093()
NegatedAtom o2093()
end_variable
begin_variable
var73
-1
2
Atom o2094()
NegatedAtom o2094()
end_variable
begin_variable
var74
-1
2
Atom o2095()
NegatedAtom o2095()
end_variable
begin_variable
var75
-1
2
Atom o2096()
NegatedAtom o2096()
end_variable
begin_variable
var76
-1
2
Atom o2100()
NegatedAtom o2100()
end_variable
begin_variable
var77
-1
2
Atom o2101()
NegatedAtom o2101()
end_variable
begin_variable
var78
-1
2
Atom o2102()
NegatedAtom o2102()
end_variable
begin_variable
var79
-1
2
Atom o2106()
NegatedAtom o2106()
end_variable
begin_variable
var80
-1
2
Atom o2109()
NegatedAtom o2109()
end_variable
begin_variable
var81
-1
2
Atom o2113()
NegatedAtom o2113()
end_variable
begin_variable
var82
-1
2
Atom o2117()
NegatedAtom o2117()
end_variable
begin_variable
var83
-1
2
Atom o1036()
NegatedAtom o1036()
end_variable
begin_variable
var84
-1
2
Atom o820()
NegatedAtom o820()
end_variable
begin_variable
var85
-1
2
Atom o453()
NegatedAtom o453()
end_variable
begin_variable
var86
-1
2
Atom o2012()
NegatedAtom o2012()
end_variable
begin_variable
var87
-1
2
Atom o3918()
NegatedAtom o3918()
end_variable
begin_variable
var88
-1
2
Atom o581()
NegatedAtom o581()
end_variable
begin_variable
var89
-1
2
Atom o575()
NegatedAtom o575()
end_variable
begin_variable
var90
-1
2
Atom o1038()
NegatedAtom o1038()
end_variable
begin_variable
var91
-1
2
Atom o1272()
NegatedAtom o1272()
end_variable
begin_variable
var92
-1
2
Atom o303()
NegatedAtom o303()
end_variable
begin_variable
var93
-1
2
Atom o304()
NegatedAtom o304()
end_variable
begin_variable
var94
-1
2
Atom o314()
NegatedAtom o314()
end_variable
begin_variable
var95
-1
2
Atom o365()
NegatedAtom o365()
end_variable
begin_variable
var96
-1
2
Atom o13()
NegatedAtom o13()
end_variable
begin_variable
var97
-1
2
Atom o1924()
NegatedAtom o1924()
end_variable
begin_variable
var98
-1
2
Atom o3508()
NegatedAtom o3508()
end_variable
begin_variable
var99
-1
2
Atom o346()
NegatedAtom o346()
end_variable
begin_variable
var100
-1
2
Atom o2121()
NegatedAtom o2121()
end_variable
begin_variable
var101
-1
2
Atom o254()
NegatedAtom o254()
end_variable
begin_variable
var102
-1
2
Atom o2123()
NegatedAtom o2123()
end_variable
begin_variable
var103
-1
2
Atom o2125()
NegatedAtom o2125()
end_variable
begin_variable
var104
-1
2
Atom o2127()
NegatedAtom o2127()
end_variable
begin_variable
var105
-1
2
Atom o2124()
NegatedAtom o2124()
end_variable
begin_variable
var106
-1
2
Atom o2126()
NegatedAtom o2126()
end_variable
begin_variable
var107
-1
2
Atom o2195()
NegatedAtom o2195()
end_variable
begin_variable
var108
-1
2
Atom o2196()
NegatedAtom o2196()
end_variable
begin_variable
var109
-1
2
Atom o3507()
NegatedAtom o3507()
end_variable
begin_variable
var110
-1
2
Atom o640()
NegatedAtom o640()
end_variable
begin_variable
var111
-1
2
Atom o299()
NegatedAtom o299()
end_variable
begin_variable
var112
-1
2
Atom o301()
NegatedAtom o301()
end_variable
begin_variable
var113
-1
2
Atom o302()
NegatedAtom o302()
end_variable
begin_variable
var114
-1
2
Atom o3334()
NegatedAtom o3334()
end_variable
begin_variable
var115
-1
2
Atom o349()
NegatedAtom o349()
end_variable
begin_variable
var116
-1
2
Atom o12()
NegatedAtom o12()
end_variable
begin_variable
var117
-1
2
Atom o3338()
NegatedAtom o3338()
end_variable
begin_variable
var118
-1
2
Atom o3792()
NegatedAtom o3792()
end_variable
begin_variable
var119
-1
2
Atom o1263()
NegatedAtom o1263()
end_variable
begin_variable
var120
-1
2
Atom o3503()
NegatedAtom o3503()
end_variable
begin_variable
var121
-1
2
Atom o3504()
NegatedAtom o3504()
end_variable
begin_variable
var122
-1
2
Atom o3506()
NegatedAtom o3506()
end_variable
begin_variable
var123
-1
2
Atom o203()
NegatedAtom o203()
end_variable
begin_variable
var124
-1
2
Atom o202()
NegatedAtom o202()
end_variable
begin_variable
var125
-1
2
Atom o1952()
NegatedAtom o1952()
end_variable
begin_variable
var126
-1
2
Atom o574()
NegatedAtom o574()
end_variable
begin_variable
var127
-1
2
Atom o3325()
NegatedAtom o3325()
end_variable
begin_variable
var128
-1
2
Atom o3326()
NegatedAtom o3326()
end_variable
begin_variable
var129
-1
2
Atom o3330()
NegatedAtom o3330()
end_variable
begin_variable
var130
-1
2
Atom o3331()
NegatedAtom o3331()
end_variable
begin_variable
var131
-1
2
Atom o1494()
NegatedAtom o1494()
end_variable
begin_variable
var132
-1
2
Atom o3333()
NegatedAtom o3333()
end_variable
begin_variable
var133
-1
2
Atom o234()
NegatedAtom o234()
end_variable
begin_variable
var134
-1
2
Atom o3505()
NegatedAtom o3505()
end_variable
begin_variable
var135
-1
2
Atom o582()
NegatedAtom o582()
end_variable
begin_variable
var136
-1
2
Atom o2744()
NegatedAtom o2744()
end_variable
begin_variable
var137
-1
2
Atom o2745()
NegatedAtom o2745()
end_variable
begin_variable
var138
-1
2
Atom o335()
NegatedAtom o335()
end_variable
begin_variable
var139
-1
2
Atom o1260()
NegatedAtom o1260()
end_variable
begin_variable
var140
-1
2
Atom o1262()
NegatedAtom o1262()
end_variable
begin_variable
var141
-1
2
Atom o238()
NegatedAtom o238()
end_variable
begin_variable
var142
-1
2
Atom o311()
NegatedAtom o311()
end_variable
begin_variable
var143
-1
2
Atom o310()
NegatedAtom o310()
end_variable
begin_variable
var144
-1
2
Atom o312()
NegatedAtom o312()
end_variable
begin_variable
var145
-1
2
Atom o516()
NegatedAtom o516()
end_variable
begin_variable
var146
-1
2
Atom o1267()
NegatedAtom o1267()
end_variable
begin_variable
var147
-1
2
Atom o1264()
NegatedAtom o1264()
end_variable
begin_variable
var148
-1
2
Atom o1269()
NegatedAtom o1269()
end_variable
begin_variable
var149
-1
2
Atom o1261()
NegatedAtom o1261()
end_variable
begin_variable
var150
-1
2
Atom o1270()
NegatedAtom o1270()
end_variable
begin_variable
var151
-1
2
Atom o1271()
NegatedAtom o1271()
end_variable
begin_variable
var152
-1
2
Atom o343()
NegatedAtom o343()
end_variable
begin_variable
var153
-1
2
Atom o344()
NegatedAtom o344()
end_variable
begin_variable
var154
-1
2
Atom o345()
NegatedAtom o345()
end_variable
begin_variable
var155
-1
2
Atom o73()
NegatedAtom o73()
end_variable
begin_variable
var156
-1
2
Atom o1041()
NegatedAtom o1041()
end_variable
begin_variable
var157
-1
2
Atom o573()
NegatedAtom o573()
end_variable
begin_variable
var158
-1
2
Atom o572()
NegatedAtom o572()
end_variable
begin_variable
var159
-1
2
Atom o74()
NegatedAtom o74()
end_variable
begin_variable
var160
-1
2
Atom o308()
NegatedAtom o308()
end_variable
begin_variable
var161
-1
2
Atom o220()
NegatedAtom o220()
end_variable
begin_variable
var162
-1
2
Atom o223()
NegatedAtom o223()
end_variable
begin_variable
var163
-1
2
Atom o305()
NegatedAtom o305()
end_variable
begin_variable
var164
-1
2
Atom o297()
NegatedAtom o297()
end_variable
begin_variable
var165
-1
2
Atom o298()
NegatedAtom o298()
end_variable
begin_variable
var166
-1
2
Atom o306()
NegatedAtom o306()
end_variable
begin_variable
var167
-1
2
Atom o296()
NegatedAtom o296()
end_variable
begin_variable
var168
-1
2
Atom o307()
NegatedAtom o307()
end_variable
begin_variable
var169
-1
2
Atom o1464()
NegatedAtom o1464()
end_variable
begin_variable
var170
-1
2
Atom o4187()
NegatedAtom o4187()
end_variable
begin_variable
var171
-1
2
Atom o351()
NegatedAtom o351()
end_variable
begin_variable
var172
-1
2
Atom o4192()
NegatedAtom o4192()
end_variable
begin_variable
var173
-1
2
Atom o3252()
NegatedAtom o3252()
end_variable
begin_variable
var174
-1
2
Atom o3253()
NegatedAtom o3253()
end_variable
begin_variable
var175
-1
2
Atom o3254()
NegatedAtom o3254()
end_variable
begin_variable
var176
-1
2
Atom o3255()
NegatedAtom o3255()
end_variable
begin_variable
var177
-1
2
Atom o3259()
NegatedAtom o3259()
end_variable
begin_variable
var178
-1
2
Atom o3261()
NegatedAtom o3261()
end_variable
begin_variable
var179
-1
2
Atom o3260()
NegatedAtom o3260()
end_variable
begin_variable
var180
-1
2
Atom o3264()
NegatedAtom o3264()
end_variable
begin_variable
var181
-1
2
Atom o3262()
NegatedAtom o3262()
end_variable
begin_variable
var182
-1
2
Atom o3265()
NegatedAtom o3265()
end_variable
begin_variable
var183
-1
2
Atom o3268()
NegatedAtom o3268()
end_variable
begin_variable
var184
-1
2
Atom o3270()
NegatedAtom o3270()
end_variable
begin_variable
var185
-1
2
Atom o3284()
NegatedAtom o3284()
end_variable
begin_variable
var186
-1
2
Atom o3267()
NegatedAtom o3267()
end_variable
begin_variable
var187
-1
2
Atom o3279()
NegatedAtom o3279()
end_variable
begin_variable
var188
-1
2
Atom o3283()
NegatedAtom o3283()
end_variable
begin_variable
var189
-1
2
Atom o3285()
NegatedAtom o3285()
end_variable
begin_variable
var190
-1
2
Atom o3288()
NegatedAtom o3288()
end_variable
begin_variable
var191
-1
2
Atom goal0()
NegatedAtom goal0()
end_variable
0
begin_state
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
1
end_state
begin_goal
1
191 0
end_goal
216
begin_operator
fu1036-pick-and-place 
1
42 0
1
0 40 -1 0
1
end_operator
begin_operator
fu1037-toast 
0
3
0 42 0 1
0 40 0 1
0 43 -1 0
1
end_operator
begin_operator
fu1038-pick-and-place 
0
3
0 41 -1 0
0 40 0 1
0 43 0 1
1
end_operator
begin_operator
fu1055-pour 
0
1
0 138 -1 0
1
end_operator
begin_operator
fu1071-pour 
0
1
0 71 -1 0
1
end_operator
begin_operator
fu1072-pour 
0
4
0 70 0 1
0 69 0 1
0 71 0 1
0 72 -1 0
1
end_operator
begin_operator
fu1073-pour 
0
4
0 72 0 1
0 73 0 1
0 74 0 1
0 75 -1 0
1
end_operator
begin_operator
fu1074-scoop 
0
2
0 76 -1 0
0 77 -1 0
1
end_operator
begin_operator
fu1075-pour 
0
4
0 75 0 1
0 76 0 1
0 77 0 1
0 78 -1 0
1
end_operator
begin_operator
fu1076-grate 
0
2
0 78 0 1
0 79 -1 0
1
end_operator
begin_operator
fu1078-pour 
0
2
0 79 0 1
0 80 -1 0
1
end_operator
begin_operator
fu1079-pour 
0
2
0 80 0 1
0 81 -1 0
1
end_operator
begin_operator
fu1080-pour 
0
2
0 81 0 1
0 82 -1 0
1
end_operator
begin_operator
fu1081-pour 
0
2
0 82 0 1
0 100 -1 0
1
end_operator
begin_operator
fu1082-pour 
0
4
0 124 0 1
0 100 0 1
0 102 -1 0
0 101 0 1
1
end_operator
begin_operator
fu1083-stir 
0
3
0 102 0 1
0 105 -1 0
0 103 -1 0
1
end_operator
begin_operator
fu1084-crack 
0
3
0 105 0 1
0 103 0 1
0 106 -1 0
1
end_operator
begin_operator
fu1085-cook 
1
106 0
1
0 104 -1 0
1
end_operator
begin_operator
fu1086-scoop-and-pour 
0
4
0 116 -1 0
0 105 -1 0
0 106 0 1
0 104 0 1
1
end_operator
begin_operator
fu1120-crack 
0
1
0 116 -1 0
1
end_operator
begin_operator
fu1131-cut 
0
2
0 37 -1 0
0 32 0 1
1
end_operator
begin_operator
fu1132-pour 
0
1
0 138 -1 0
1
end_operator
begin_operator
fu1133-put-inside 
0
3
0 107 -1 0
0 108 -1 0
0 138 0 1
1
end_operator
begin_operator
fu1135-remove 
0
3
0 107 0 1
0 108 0 1
0 138 -1 0
1
end_operator
begin_operator
fu1150-crack 
0
4
0 111 0 1
0 152 -1 0
0 153 -1 0
0 154 -1 0
1
end_operator
begin_operator
fu1151-beat 
0
4
0 169 -1 0
0 152 0 1
0 153 0 1
0 154 0 1
1
end_operator
begin_operator
fu1216-pick-and-place 
0
2
0 24 -1 0
0 25 -1 0
1
end_operator
begin_operator
fu1217-break 
0
3
0 24 0 1
0 25 0 1
0 26 -1 0
1
end_operator
begin_operator
fu1218-pick-and-place 
0
4
0 26 0 1
0 29 -1 0
0 28 -1 0
0 27 0 1
1
end_operator
begin_operator
fu1219-press 
0
3
0 29 0 1
0 28 0 1
0 30 -1 0
1
end_operator
begin_operator
fu1220-drain 
0
3
0 29 0 1
0 30 0 1
0 31 -1 0
1
end_operator
begin_operator
fu1221-crack 
0
2
0 31 0 1
0 141 -1 0
1
end_operator
begin_operator
fu124-pour 
0
2
0 12 -1 0
0 13 -1 0
1
end_operator
begin_operator
fu125-sift 
0
4
0 162 -1 0
0 12 0 1
0 13 0 1
0 167 -1 0
1
end_operator
begin_operator
fu126-scoop 
0
4
0 162 0 1
0 167 0 1
0 164 -1 0
0 165 -1 0
1
end_operator
begin_operator
fu127-crack 
0
2
0 96 -1 0
0 111 -1 0
1
end_operator
begin_operator
fu128-stir 
1
111 0
2
0 96 0 1
0 112 -1 0
1
end_operator
begin_operator
fu1287-cut 
0
2
0 34 0 1
0 36 -1 0
1
end_operator
begin_operator
fu1288-pick-and-place 
0
4
0 34 0 1
0 36 0 1
0 73 -1 0
0 74 -1 0
1
end_operator
begin_operator
fu129-sprinkle 
0
4
0 133 0 1
0 111 0 1
0 112 0 1
0 113 -1 0
1
end_operator
begin_operator
fu1295-pour 
0
2
0 155 -1 0
0 159 -1 0
1
end_operator
begin_operator
fu1296-pour 
0
1
0 133 -1 0
1
end_operator
begin_operator
fu130-pour 
0
3
0 113 0 1
0 92 0 1
0 93 -1 0
1
end_operator
begin_operator
fu131-mix 
0
3
0 93 0 1
0 163 -1 0
0 166 -1 0
1
end_operator
begin_operator
fu132-pour 
0
6
0 167 -1 0
0 164 0 1
0 165 0 1
0 163 0 1
0 166 0 1
0 168 -1 0
1
end_operator
begin_operator
fu133-stir 
0
4
0 167 0 1
0 166 0 1
0 168 0 1
0 160 -1 0
1
end_operator
begin_operator
fu134-scoop 
0
4
0 162 0 1
0 167 0 1
0 143 -1 0
0 142 -1 0
1
end_operator
begin_operator
fu135-pour 
0
5
0 167 -1 0
0 160 0 1
0 143 0 1
0 142 0 1
0 144 -1 0
1
end_operator
begin_operator
fu136-stir 
0
3
0 167 0 1
0 160 -1 0
0 144 0 1
1
end_operator
begin_operator
fu1397-shake 
0
1
0 84 -1 0
1
end_operator
begin_operator
fu1408-crack 
0
1
0 14 -1 0
1
end_operator
begin_operator
fu1409-pour 
0
3
0 96 -1 0
0 14 0 1
0 111 -1 0
1
end_operator
begin_operator
fu1410-pour 
0
3
0 96 0 1
0 97 -1 0
0 92 0 1
1
end_operator
begin_operator
fu1411-mix 
0
2
0 97 0 1
0 163 -1 0
1
end_operator
begin_operator
fu1430-scoop 
0
2
0 136 -1 0
0 137 -1 0
1
end_operator
begin_operator
fu147-crack 
0
3
0 7 -1 0
0 8 -1 0
0 9 -1 0
1
end_operator
begin_operator
fu148-pour 
0
6
0 7 0 1
0 8 0 1
0 9 0 1
0 152 -1 0
0 153 -1 0
0 154 -1 0
1
end_operator
begin_operator
fu149-sprinkle 
0
3
0 133 0 1
0 152 0 1
0 99 -1 0
1
end_operator
begin_operator
fu150-sprinkle 
0
2
0 99 0 1
0 115 -1 0
1
end_operator
begin_operator
fu151-whisk 
0
4
0 153 0 1
0 154 0 1
0 115 0 1
0 171 -1 0
1
end_operator
begin_operator
fu1571-pick-and-place 
0
2
0 45 -1 0
0 44 -1 0
1
end_operator
begin_operator
fu1572-pick-and-place 
0
4
0 45 0 1
0 44 0 1
0 42 -1 0
0 39 -1 0
1
end_operator
begin_operator
fu1573-turn-on 
0
2
0 39 0 1
0 38 -1 0
1
end_operator
begin_operator
fu1574-heat 
0
3
0 42 0 1
0 43 -1 0
0 38 0 1
1
end_operator
begin_operator
fu1576-pick-and-place 
0
2
0 41 -1 0
0 43 0 1
1
end_operator
begin_operator
fu158-pour 
0
2
0 161 -1 0
0 95 -1 0
1
end_operator
begin_operator
fu159-crack 
0
2
0 96 -1 0
0 95 0 1
1
end_operator
begin_operator
fu1618-cut-open 
0
1
0 11 -1 0
1
end_operator
begin_operator
fu1619-pick-and-place 
0
3
0 22 -1 0
0 11 0 1
0 15 -1 0
1
end_operator
begin_operator
fu1620-put-inside 
0
3
0 108 -1 0
0 22 0 1
0 17 -1 0
1
end_operator
begin_operator
fu1621-defrost 
0
3
0 15 0 1
0 17 0 1
0 19 -1 0
1
end_operator
begin_operator
fu1622-remove 
0
2
0 22 -1 0
0 17 0 1
1
end_operator
begin_operator
fu1623-pick-and-place 
0
4
0 22 0 1
0 19 0 1
0 23 -1 0
0 21 -1 0
1
end_operator
begin_operator
fu1624-peel 
0
2
0 21 0 1
0 18 -1 0
1
end_operator
begin_operator
fu1625-wash 
0
2
0 18 0 1
0 16 -1 0
1
end_operator
begin_operator
fu1626-pick-and-place 
0
3
0 23 -1 0
0 18 -1 0
0 16 0 1
1
end_operator
begin_operator
fu1627-dice 
0
2
0 18 0 1
0 20 -1 0
1
end_operator
begin_operator
fu1628-pick-and-place 
0
3
0 22 -1 0
0 23 0 1
0 20 0 1
1
end_operator
begin_operator
fu163-fill 
0
3
0 124 -1 0
0 101 -1 0
0 6 0 1
1
end_operator
begin_operator
fu1679-pick-and-place 
0
3
0 59 -1 0
0 33 0 1
0 54 -1 0
1
end_operator
begin_operator
fu1680-cut-off-ends 
0
3
0 59 0 1
0 54 0 1
0 57 -1 0
1
end_operator
begin_operator
fu1681-peel 
0
2
0 57 0 1
0 58 -1 0
1
end_operator
begin_operator
fu1682-pick-and-place 
0
2
0 58 0 1
0 55 -1 0
1
end_operator
begin_operator
fu1686-pick-and-place 
0
3
0 59 -1 0
0 58 -1 0
0 55 0 1
1
end_operator
begin_operator
fu1706-chop 
0
2
0 60 -1 0
0 56 0 1
1
end_operator
begin_operator
fu1725-grate 
0
2
0 173 -1 0
0 174 -1 0
1
end_operator
begin_operator
fu1726-grate 
0
2
0 174 -1 0
0 175 -1 0
1
end_operator
begin_operator
fu1727-pour 
0
4
0 173 0 1
0 174 0 1
0 175 0 1
0 176 -1 0
1
end_operator
begin_operator
fu1728-pour 
0
3
0 176 0 1
0 177 -1 0
0 179 -1 0
1
end_operator
begin_operator
fu1729-pour 
0
3
0 177 0 1
0 179 -1 0
0 178 -1 0
1
end_operator
begin_operator
fu1730-pour 
0
2
0 178 0 1
0 181 -1 0
1
end_operator
begin_operator
fu1731-mix 
0
4
0 179 0 1
0 181 0 1
0 180 0 1
0 182 -1 0
1
end_operator
begin_operator
fu1732-sprinkle 
0
4
0 181 0 1
0 182 0 1
0 186 -1 0
0 183 -1 0
1
end_operator
begin_operator
fu1733-pick-and-place 
0
1
0 184 -1 0
1
end_operator
begin_operator
fu1734-spray 
0
3
0 45 0 1
0 44 0 1
0 46 -1 0
1
end_operator
begin_operator
fu1735-pick-and-place 
0
4
0 45 0 1
0 46 0 1
0 47 -1 0
0 49 -1 0
1
end_operator
begin_operator
fu1736-heat 
0
3
0 47 0 1
0 49 0 1
0 48 -1 0
1
end_operator
begin_operator
fu1737-flip 
0
3
0 49 0 1
0 48 0 1
0 50 -1 0
1
end_operator
begin_operator
fu1738-heat 
0
4
0 186 0 1
0 183 0 1
0 184 0 1
0 187 -1 0
1
end_operator
begin_operator
fu1739-flip 
0
3
0 49 0 1
0 50 0 1
0 51 -1 0
1
end_operator
begin_operator
fu1741-remove 
0
4
0 49 0 1
0 51 0 1
0 188 -1 0
0 185 -1 0
1
end_operator
begin_operator
fu1742-scoop-and-pour 
0
4
0 186 0 1
0 187 0 1
0 188 0 1
0 189 -1 0
1
end_operator
begin_operator
fu1743-pick-and-place 
0
4
0 188 0 1
0 185 0 1
0 189 0 1
0 190 -1 0
1
end_operator
begin_operator
fu1744-peel 
0
1
0 65 -1 0
1
end_operator
begin_operator
fu1745-pick-and-place 
0
3
0 65 0 1
0 66 -1 0
0 67 -1 0
1
end_operator
begin_operator
fu1746-chop 
0
3
0 66 0 1
0 67 0 1
0 68 -1 0
1
end_operator
begin_operator
fu1747-pour 
0
3
0 70 -1 0
0 67 0 1
0 68 0 1
1
end_operator
begin_operator
fu1760-pour 
0
2
0 161 -1 0
0 162 -1 0
1
end_operator
begin_operator
fu1761-pour 
0
1
0 92 -1 0
1
end_operator
begin_operator
fu1765-pour 
0
2
0 127 -1 0
0 128 -1 0
1
end_operator
begin_operator
fu1766-remove 
0
1
0 10 -1 0
1
end_operator
begin_operator
fu1767-scoop 
0
3
0 10 0 1
0 129 -1 0
0 130 -1 0
1
end_operator
begin_operator
fu1768-scrape 
0
6
0 131 -1 0
0 127 0 1
0 128 0 1
0 129 0 1
0 130 0 1
0 132 -1 0
1
end_operator
begin_operator
fu1769-pour 
0
3
0 133 0 1
0 132 0 1
0 114 -1 0
1
end_operator
begin_operator
fu1770-mix 
1
114 0
1
0 130 0 1
1
end_operator
begin_operator
fu1771-pour 
0
1
0 86 -1 0
1
end_operator
begin_operator
fu1772-pour 
0
3
0 86 0 1
0 114 0 1
0 117 -1 0
1
end_operator
begin_operator
fu1774-pour 
1
116 0
2
0 141 0 1
0 117 0 1
1
end_operator
begin_operator
fu1825-remove 
0
2
0 45 -1 0
0 40 0 1
1
end_operator
begin_operator
fu1872-crack 
0
2
0 120 -1 0
0 121 -1 0
1
end_operator
begin_operator
fu1873-pour 
0
6
0 136 0 1
0 137 0 1
0 120 0 1
0 121 0 1
0 134 -1 0
0 122 -1 0
1
end_operator
begin_operator
fu1874-pour 
0
3
0 133 0 1
0 134 0 1
0 109 -1 0
1
end_operator
begin_operator
fu1875-shake 
0
2
0 109 0 1
0 98 -1 0
1
end_operator
begin_operator
fu1876-pour 
0
3
0 143 0 1
0 94 -1 0
0 98 0 1
1
end_operator
begin_operator
fu194-beat 
0
5
0 111 -1 0
0 7 0 1
0 8 0 1
0 9 0 1
0 85 -1 0
1
end_operator
begin_operator
fu197-chop 
0
1
0 2 -1 0
1
end_operator
begin_operator
fu2031-pour 
0
2
0 155 -1 0
0 159 -1 0
1
end_operator
begin_operator
fu2045-mix 
1
116 0
1
0 141 0 1
1
end_operator
begin_operator
fu2046-pour 
0
2
0 116 0 1
0 118 -1 0
1
end_operator
begin_operator
fu2095-crack 
0
2
0 116 -1 0
0 141 -1 0
1
end_operator
begin_operator
fu2096-mix 
1
116 0
1
0 141 0 1
1
end_operator
begin_operator
fu2125-pour 
0
1
0 87 -1 0
1
end_operator
begin_operator
fu2126-pour 
0
3
0 125 0 1
0 87 0 1
0 159 -1 0
1
end_operator
begin_operator
fu2141-pour 
0
2
0 116 0 1
0 118 -1 0
1
end_operator
begin_operator
fu2142-mix 
0
3
0 141 0 1
0 163 -1 0
0 118 0 1
1
end_operator
begin_operator
fu2155-scoop 
0
3
0 164 -1 0
0 94 0 1
0 145 -1 0
1
end_operator
begin_operator
fu2156-pour 
0
4
0 161 -1 0
0 162 -1 0
0 164 0 1
0 145 0 1
1
end_operator
begin_operator
fu2157-scoop 
0
3
0 136 -1 0
0 137 -1 0
0 122 0 1
1
end_operator
begin_operator
fu2158-pour 
0
4
0 162 0 1
0 136 0 1
0 137 0 1
0 159 -1 0
1
end_operator
begin_operator
fu2165-stir 
1
116 0
1
0 141 0 1
1
end_operator
begin_operator
fu225-pour 
0
2
0 164 -1 0
0 145 -1 0
1
end_operator
begin_operator
fu226-pour 
0
3
0 164 0 1
0 95 -1 0
0 145 0 1
1
end_operator
begin_operator
fu2300-sprinkle 
0
2
0 169 0 1
0 170 -1 0
1
end_operator
begin_operator
fu2301-grind 
0
2
0 171 -1 0
0 170 0 1
1
end_operator
begin_operator
fu2302-grate 
0
2
0 4 -1 0
0 5 -1 0
1
end_operator
begin_operator
fu2303-pick-and-place 
0
4
0 175 -1 0
0 4 0 1
0 5 0 1
0 172 -1 0
1
end_operator
begin_operator
fu2304-pour 
0
4
0 175 0 1
0 180 -1 0
0 171 0 1
0 172 0 1
1
end_operator
begin_operator
fu234-turn-on 
0
1
0 124 -1 0
1
end_operator
begin_operator
fu260-pick-and-place 
0
2
0 138 -1 0
0 158 -1 0
1
end_operator
begin_operator
fu261-pour 
0
4
0 138 0 1
0 157 -1 0
0 155 0 1
0 159 0 1
1
end_operator
begin_operator
fu262-mix 
0
4
0 158 0 1
0 157 0 1
0 126 -1 0
0 159 0 1
1
end_operator
begin_operator
fu263-beat 
0
2
0 126 0 1
0 89 -1 0
1
end_operator
begin_operator
fu267-crack 
0
1
0 88 -1 0
1
end_operator
begin_operator
fu268-pour 
0
4
0 141 -1 0
0 89 0 1
0 88 0 1
0 135 -1 0
1
end_operator
begin_operator
fu269-beat 
0
5
0 141 0 1
0 163 -1 0
0 158 0 1
0 135 0 1
0 159 0 1
1
end_operator
begin_operator
fu298-pour 
0
1
0 110 -1 0
1
end_operator
begin_operator
fu299-pour 
0
4
0 161 0 1
0 162 0 1
0 145 -1 0
0 110 0 1
1
end_operator
begin_operator
fu370-pick-and-place 
0
1
0 3 -1 0
1
end_operator
begin_operator
fu41-chop 
0
2
0 59 0 1
0 60 -1 0
1
end_operator
begin_operator
fu42-pour 
0
4
0 59 0 1
0 60 0 1
0 70 -1 0
0 69 -1 0
1
end_operator
begin_operator
fu422-pick-and-place 
0
3
0 59 -1 0
0 0 0 1
0 56 -1 0
1
end_operator
begin_operator
fu423-chop 
0
3
0 59 0 1
0 60 -1 0
0 56 0 1
1
end_operator
begin_operator
fu424-pour 
0
4
0 59 0 1
0 60 0 1
0 70 -1 0
0 69 -1 0
1
end_operator
begin_operator
fu446-turn-on 
0
1
0 6 -1 0
1
end_operator
begin_operator
fu447-fill 
0
2
0 6 0 1
0 27 -1 0
1
end_operator
begin_operator
fu459-peel 
0
1
0 0 -1 0
1
end_operator
begin_operator
fu467-pour 
0
4
0 59 0 1
0 60 0 1
0 70 -1 0
0 69 -1 0
1
end_operator
begin_operator
fu491-open 
0
1
0 61 -1 0
1
end_operator
begin_operator
fu492-scrape 
0
2
0 61 0 1
0 62 -1 0
1
end_operator
begin_operator
fu493-pick-and-place 
0
3
0 53 0 1
0 65 -1 0
0 70 -1 0
1
end_operator
begin_operator
fu494-pour 
0
1
0 84 -1 0
1
end_operator
begin_operator
fu495-pour 
0
2
0 52 0 1
0 63 -1 0
1
end_operator
begin_operator
fu496-scoop-and-pour 
0
3
0 62 0 1
0 63 0 1
0 64 -1 0
1
end_operator
begin_operator
fu497-pour 
0
4
0 65 0 1
0 64 0 1
0 83 -1 0
0 70 0 1
1
end_operator
begin_operator
fu498-pour 
0
3
0 83 0 1
0 90 -1 0
0 84 0 1
1
end_operator
begin_operator
fu499-pour 
0
4
0 90 0 1
0 156 -1 0
0 155 0 1
0 159 0 1
1
end_operator
begin_operator
fu5-crack 
0
2
0 116 -1 0
0 96 -1 0
1
end_operator
begin_operator
fu520-pour 
0
1
0 92 -1 0
1
end_operator
begin_operator
fu543-turn-on 
0
1
0 1 -1 0
1
end_operator
begin_operator
fu544-fill 
0
2
0 123 -1 0
0 1 0 1
1
end_operator
begin_operator
fu56-pick-and-place 
0
1
0 34 -1 0
1
end_operator
begin_operator
fu57-pick-and-place 
0
2
0 34 0 1
0 35 -1 0
1
end_operator
begin_operator
fu579-pour 
0
2
0 124 -1 0
0 101 -1 0
1
end_operator
begin_operator
fu58-cut 
0
2
0 35 0 1
0 36 -1 0
1
end_operator
begin_operator
fu611-scrape 
0
4
0 139 -1 0
0 149 -1 0
0 138 0 1
0 158 0 1
1
end_operator
begin_operator
fu612-pour 
0
5
0 156 -1 0
0 139 0 1
0 140 -1 0
0 155 0 1
0 159 0 1
1
end_operator
begin_operator
fu613-pour 
0
5
0 116 0 1
0 140 0 1
0 119 -1 0
0 147 -1 0
0 141 0 1
1
end_operator
begin_operator
fu614-pour 
0
3
0 119 0 1
0 146 -1 0
0 148 -1 0
1
end_operator
begin_operator
fu615-blend 
0
7
0 156 0 1
0 149 0 1
0 147 0 1
0 146 0 1
0 148 0 1
0 150 -1 0
0 151 -1 0
1
end_operator
begin_operator
fu616-detach 
0
2
0 150 0 1
0 91 -1 0
1
end_operator
begin_operator
fu617-pour 
0
3
0 151 0 1
0 91 0 1
0 163 -1 0
1
end_operator
begin_operator
fu618-pour 
0
4
0 161 0 1
0 162 0 1
0 163 0 1
0 168 -1 0
1
end_operator
begin_operator
fu630-pick-and-place 
0
2
0 45 -1 0
0 44 -1 0
1
end_operator
begin_operator
fu711-beat 
0
4
0 169 -1 0
0 152 0 1
0 153 0 1
0 154 0 1
1
end_operator
begin_operator
fu723-dice 
0
1
0 2 -1 0
1
end_operator
begin_operator
fu724-pick-and-place 
0
3
0 52 -1 0
0 2 0 1
0 3 0 1
1
end_operator
begin_operator
fu728-pick-and-place 
0
2
0 41 -1 0
0 37 -1 0
1
end_operator
begin_operator
fu729-scoop-and-pour 
0
2
0 131 0 1
0 138 -1 0
1
end_operator
begin_operator
fu738-take-apart 
0
1
0 33 -1 0
1
end_operator
begin_operator
fu739-peel 
0
2
0 53 -1 0
0 33 0 1
1
end_operator
begin_operator
fu740-pick-and-place 
0
3
0 53 0 1
0 59 -1 0
0 66 -1 0
1
end_operator
begin_operator
fu749-pick-and-place 
0
2
0 41 -1 0
0 32 -1 0
1
end_operator
begin_operator
fu820-beat 
0
5
0 111 -1 0
0 7 0 1
0 8 0 1
0 9 0 1
0 85 -1 0
1
end_operator
begin_operator
fu865-pick-and-place 
0
2
0 41 -1 0
0 32 -1 0
1
end_operator
begin_operator
fu866-slice 
0
2
0 37 -1 0
0 32 0 1
1
end_operator
begin_operator
fu867-pick-and-place 
0
4
0 45 -1 0
0 44 -1 0
0 41 0 1
0 37 0 1
1
end_operator
begin_operator
fu884-pick-and-place 
0
3
0 158 -1 0
0 157 -1 0
0 155 0 1
1
end_operator
begin_operator
fu885-blend 
1
157 0
2
0 158 0 1
0 159 0 1
1
end_operator
begin_operator
fu886-crack 
0
2
0 141 -1 0
0 157 0 1
1
end_operator
begin_operator
fu887-blend 
1
135 0
1
0 141 0 1
1
end_operator
begin_operator
fu91-pour 
1
155 0
1
0 159 0 1
1
end_operator
begin_operator
fu974-crack 
0
1
0 7 -1 0
1
end_operator
begin_operator
fu975-beat 
0
2
0 7 0 1
0 85 -1 0
1
end_operator
begin_operator
fu976-pour 
0
3
0 97 -1 0
0 111 0 1
0 85 0 1
1
end_operator
begin_operator
fu994-pour 
0
5
0 125 -1 0
0 124 0 1
0 123 0 1
0 155 0 1
0 159 0 1
1
end_operator
begin_operator
reach_goal0 
1
190 0
1
0 191 -1 0
1
end_operator
0
