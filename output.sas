begin_version
3
end_version
begin_metric
0
end_metric
239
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
Atom o668()
NegatedAtom o668()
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
Atom o427()
NegatedAtom o427()
end_variable
begin_variable
var5
-1
2
Atom o4222()
NegatedAtom o4222()
end_variable
begin_variable
var6
-1
2
Atom o4223()
NegatedAtom o4223()
end_variable
begin_variable
var7
-1
2
Atom o4221()
NegatedAtom o4221()
end_variable
begin_variable
var8
-1
2
Atom o4224()
NegatedAtom o4224()
end_variable
begin_variable
var9
-1
2
Atom o4216()
NegatedAtom o4216()
end_variable
begin_variable
var10
-1
2
Atom o4217()
NegatedAtom o4217()
end_variable
begin_variable
var11
-1
2
Atom o376()
NegatedAtom o376()
end_variable
begin_variable
var12
-1
2
Atom o3543()
NegatedAtom o3543()
end_variable
begin_variable
var13
-1
2
Atom o3544()
NegatedAtom o3544()
end_variable
begin_variable
var14
-1
2
Atom o340()
NegatedAtom o340()
end_variable
begin_variable
var15
-1
2
Atom o341()
NegatedAtom o341()
end_variable
begin_variable
var16
-1
2
Atom o342()
NegatedAtom o342()
end_variable
begin_variable
var17
-1
2
Atom o3329()
NegatedAtom o3329()
end_variable
begin_variable
var18
-1
2
Atom o3072()
NegatedAtom o3072()
end_variable
begin_variable
var19
-1
2
Atom o2983()
NegatedAtom o2983()
end_variable
begin_variable
var20
-1
2
Atom o2984()
NegatedAtom o2984()
end_variable
begin_variable
var21
-1
2
Atom o2985()
NegatedAtom o2985()
end_variable
begin_variable
var22
-1
2
Atom o2986()
NegatedAtom o2986()
end_variable
begin_variable
var23
-1
2
Atom o2982()
NegatedAtom o2982()
end_variable
begin_variable
var24
-1
2
Atom o4218()
NegatedAtom o4218()
end_variable
begin_variable
var25
-1
2
Atom o294()
NegatedAtom o294()
end_variable
begin_variable
var26
-1
2
Atom o295()
NegatedAtom o295()
end_variable
begin_variable
var27
-1
2
Atom o2712()
NegatedAtom o2712()
end_variable
begin_variable
var28
-1
2
Atom o2464()
NegatedAtom o2464()
end_variable
begin_variable
var29
-1
2
Atom o3074()
NegatedAtom o3074()
end_variable
begin_variable
var30
-1
2
Atom o3082()
NegatedAtom o3082()
end_variable
begin_variable
var31
-1
2
Atom o3075()
NegatedAtom o3075()
end_variable
begin_variable
var32
-1
2
Atom o3080()
NegatedAtom o3080()
end_variable
begin_variable
var33
-1
2
Atom o3077()
NegatedAtom o3077()
end_variable
begin_variable
var34
-1
2
Atom o3083()
NegatedAtom o3083()
end_variable
begin_variable
var35
-1
2
Atom o3079()
NegatedAtom o3079()
end_variable
begin_variable
var36
-1
2
Atom o2367()
NegatedAtom o2367()
end_variable
begin_variable
var37
-1
2
Atom o3078()
NegatedAtom o3078()
end_variable
begin_variable
var38
-1
2
Atom o2324()
NegatedAtom o2324()
end_variable
begin_variable
var39
-1
2
Atom o2325()
NegatedAtom o2325()
end_variable
begin_variable
var40
-1
2
Atom o2326()
NegatedAtom o2326()
end_variable
begin_variable
var41
-1
2
Atom o76()
NegatedAtom o76()
end_variable
begin_variable
var42
-1
2
Atom o2328()
NegatedAtom o2328()
end_variable
begin_variable
var43
-1
2
Atom o2327()
NegatedAtom o2327()
end_variable
begin_variable
var44
-1
2
Atom o2329()
NegatedAtom o2329()
end_variable
begin_variable
var45
-1
2
Atom o2330()
NegatedAtom o2330()
end_variable
begin_variable
var46
-1
2
Atom o2307()
NegatedAtom o2307()
end_variable
begin_variable
var47
-1
2
Atom o2308()
NegatedAtom o2308()
end_variable
begin_variable
var48
-1
2
Atom o2291()
NegatedAtom o2291()
end_variable
begin_variable
var49
-1
2
Atom o3759()
NegatedAtom o3759()
end_variable
begin_variable
var50
-1
2
Atom o1769()
NegatedAtom o1769()
end_variable
begin_variable
var51
-1
2
Atom o2292()
NegatedAtom o2292()
end_variable
begin_variable
var52
-1
2
Atom o3762()
NegatedAtom o3762()
end_variable
begin_variable
var53
-1
2
Atom o1707()
NegatedAtom o1707()
end_variable
begin_variable
var54
-1
2
Atom o2665()
NegatedAtom o2665()
end_variable
begin_variable
var55
-1
2
Atom o4210()
NegatedAtom o4210()
end_variable
begin_variable
var56
-1
2
Atom o664()
NegatedAtom o664()
end_variable
begin_variable
var57
-1
2
Atom o2850()
NegatedAtom o2850()
end_variable
begin_variable
var58
-1
2
Atom o2851()
NegatedAtom o2851()
end_variable
begin_variable
var59
-1
2
Atom o395()
NegatedAtom o395()
end_variable
begin_variable
var60
-1
2
Atom o2852()
NegatedAtom o2852()
end_variable
begin_variable
var61
-1
2
Atom o4213()
NegatedAtom o4213()
end_variable
begin_variable
var62
-1
2
Atom o1847()
NegatedAtom o1847()
end_variable
begin_variable
var63
-1
2
Atom o1848()
NegatedAtom o1848()
end_variable
begin_variable
var64
-1
2
Atom o1836()
NegatedAtom o1836()
end_variable
begin_variable
var65
-1
2
Atom o1838()
NegatedAtom o1838()
end_variable
begin_variable
var66
-1
2
Atom o1839()
NegatedAtom o1839()
end_variable
begin_variable
var67
-1
2
Atom o1706()
NegatedAtom o1706()
end_variable
begin_variable
var68
-1
2
Atom o1840()
NegatedAtom o1840()
end_variable
begin_variable
var69
-1
2
Atom o4169()
NegatedAtom o4169()
end_variable
begin_variable
var70
-1
2
Atom o1841()
NegatedAtom o1841()
end_variable
begin_variable
var71
-1
2
Atom o1843()
NegatedAtom o1843()
end_variable
begin_variable
var72
-1
2
Atom o626()
NegatedAtom o626()
end_variable
begin_variable
var73
-1
2
Atom o627()
NegatedAtom o627()
end_variable
begin_variable
var74
-1
2
Atom o628()
NegatedAtom o628()
end_variable
begin_variable
var75
-1
2
Atom o629()
NegatedAtom o629()
end_variable
begin_variable
var76
-1
2
Atom o1844()
NegatedAtom o1844()
end_variable
begin_variable
var77
-1
2
Atom o1849()
NegatedAtom o1849()
end_variable
begin_variable
var78
-1
2
Atom o162()
NegatedAtom o162()
end_variable
begin_variable
var79
-1
2
Atom o2847()
NegatedAtom o2847()
end_variable
begin_variable
var80
-1
2
Atom o689()
NegatedAtom o689()
end_variable
begin_variable
var81
-1
2
Atom o2309()
NegatedAtom o2309()
end_variable
begin_variable
var82
-1
2
Atom o1564()
NegatedAtom o1564()
end_variable
begin_variable
var83
-1
2
Atom o1563()
NegatedAtom o1563()
end_variable
begin_variable
var84
-1
2
Atom o1565()
NegatedAtom o1565()
end_variable
begin_variable
var85
-1
2
Atom o2465()
NegatedAtom o2465()
end_variable
begin_variable
var86
-1
2
Atom o1566()
NegatedAtom o1566()
end_variable
begin_variable
var87
-1
2
Atom o1851()
NegatedAtom o1851()
end_variable
begin_variable
var88
-1
2
Atom o3754()
NegatedAtom o3754()
end_variable
begin_variable
var89
-1
2
Atom o3755()
NegatedAtom o3755()
end_variable
begin_variable
var90
-1
2
Atom o1517()
NegatedAtom o1517()
end_variable
begin_variable
var91
-1
2
Atom o1483()
NegatedAtom o1483()
end_variable
begin_variable
var92
-1
2
Atom o4219()
NegatedAtom o4219()
end_variable
begin_variable
var93
-1
2
Atom o4229()
NegatedAtom o4229()
end_variable
begin_variable
var94
-1
2
Atom o4231()
NegatedAtom o4231()
end_variable
begin_variable
var95
-1
2
Atom o4225()
NegatedAtom o4225()
end_variable
begin_variable
var96
-1
2
Atom o4226()
NegatedAtom o4226()
end_variable
begin_variable
var97
-1
2
Atom o4233()
NegatedAtom o4233()
end_variable
begin_variable
var98
-1
2
Atom o332()
NegatedAtom o332()
end_variable
begin_variable
var99
-1
2
Atom o4235()
NegatedAtom o4235()
end_variable
begin_variable
var100
-1
2
Atom o2915()
NegatedAtom o2915()
end_variable
begin_variable
var101
-1
2
Atom o2916()
NegatedAtom o2916()
end_variable
begin_variable
var102
-1
2
Atom o4237()
NegatedAtom o4237()
end_variable
begin_variable
var103
-1
2
Atom o2311()
NegatedAtom o2311()
end_variable
begin_variable
var104
-1
2
Atom o2681()
NegatedAtom o2681()
end_variable
begin_variable
var105
-1
2
Atom o142()
NegatedAtom o142()
end_variable
begin_variable
var106
-1
2
Atom o145()
NegatedAtom o145()
end_variable
begin_variable
var107
-1
2
Atom o146()
NegatedAtom o146()
end_variable
begin_variable
var108
-1
2
Atom o1029()
NegatedAtom o1029()
end_variable
begin_variable
var109
-1
2
Atom o1025()
NegatedAtom o1025()
end_variable
begin_variable
var110
-1
2
Atom o3180()
NegatedAtom o3180()
end_variable
begin_variable
var111
-1
2
Atom o3184()
NegatedAtom o3184()
end_variable
begin_variable
var112
-1
2
Atom o891()
NegatedAtom o891()
end_variable
begin_variable
var113
-1
2
Atom o3181()
NegatedAtom o3181()
end_variable
begin_variable
var114
-1
2
Atom o3182()
NegatedAtom o3182()
end_variable
begin_variable
var115
-1
2
Atom o108()
NegatedAtom o108()
end_variable
begin_variable
var116
-1
2
Atom o110()
NegatedAtom o110()
end_variable
begin_variable
var117
-1
2
Atom o1020()
NegatedAtom o1020()
end_variable
begin_variable
var118
-1
2
Atom o1023()
NegatedAtom o1023()
end_variable
begin_variable
var119
-1
2
Atom o1031()
NegatedAtom o1031()
end_variable
begin_variable
var120
-1
2
Atom o1034()
NegatedAtom o1034()
end_variable
begin_variable
var121
-1
2
Atom o1026()
NegatedAtom o1026()
end_variable
begin_variable
var122
-1
2
Atom o1518()
NegatedAtom o1518()
end_variable
begin_variable
var123
-1
2
Atom o3290()
NegatedAtom o3290()
end_variable
begin_variable
var124
-1
2
Atom o3291()
NegatedAtom o3291()
end_variable
begin_variable
var125
-1
2
Atom o112()
NegatedAtom o112()
end_variable
begin_variable
var126
-1
2
Atom o111()
NegatedAtom o111()
end_variable
begin_variable
var127
-1
2
Atom o2091()
NegatedAtom o2091()
end_variable
begin_variable
var128
-1
2
Atom o2093()
NegatedAtom o2093()
end_variable
begin_variable
var129
-1
2
Atom o2094()
NegatedAtom o2094()
end_variable
begin_variable
var130
-1
2
Atom o2095()
NegatedAtom o2095()
end_variable
begin_variable
var131
-1
2
Atom o2096()
NegatedAtom o2096()
end_variable
begin_variable
var132
-1
2
Atom o2100()
NegatedAtom o2100()
end_variable
begin_variable
var133
-1
2
Atom o2101()
NegatedAtom o2101()
end_variable
begin_variable
var134
-1
2
Atom o2102()
NegatedAtom o2102()
end_variable
begin_variable
var135
-1
2
Atom o2106()
NegatedAtom o2106()
end_variable
begin_variable
var136
-1
2
Atom o2109()
NegatedAtom o2109()
end_variable
begin_variable
var137
-1
2
Atom o2113()
NegatedAtom o2113()
end_variable
begin_variable
var138
-1
2
Atom o2117()
NegatedAtom o2117()
end_variable
begin_variable
var139
-1
2
Atom o1036()
NegatedAtom o1036()
end_variable
begin_variable
var140
-1
2
Atom o820()
NegatedAtom o820()
end_variable
begin_variable
var141
-1
2
Atom o453()
NegatedAtom o453()
end_variable
begin_variable
var142
-1
2
Atom o2012()
NegatedAtom o2012()
end_variable
begin_variable
var143
-1
2
Atom o3918()
NegatedAtom o3918()
end_variable
begin_variable
var144
-1
2
Atom o581()
NegatedAtom o581()
end_variable
begin_variable
var145
-1
2
Atom o575()
NegatedAtom o575()
end_variable
begin_variable
var146
-1
2
Atom o1038()
NegatedAtom o1038()
end_variable
begin_variable
var147
-1
2
Atom o1272()
NegatedAtom o1272()
end_variable
begin_variable
var148
-1
2
Atom o303()
NegatedAtom o303()
end_variable
begin_variable
var149
-1
2
Atom o304()
NegatedAtom o304()
end_variable
begin_variable
var150
-1
2
Atom o314()
NegatedAtom o314()
end_variable
begin_variable
var151
-1
2
Atom o365()
NegatedAtom o365()
end_variable
begin_variable
var152
-1
2
Atom o13()
NegatedAtom o13()
end_variable
begin_variable
var153
-1
2
Atom o1924()
NegatedAtom o1924()
end_variable
begin_variable
var154
-1
2
Atom o3508()
NegatedAtom o3508()
end_variable
begin_variable
var155
-1
2
Atom o2121()
NegatedAtom o2121()
end_variable
begin_variable
var156
-1
2
Atom o254()
NegatedAtom o254()
end_variable
begin_variable
var157
-1
2
Atom o2123()
NegatedAtom o2123()
end_variable
begin_variable
var158
-1
2
Atom o2125()
NegatedAtom o2125()
end_variable
begin_variable
var159
-1
2
Atom o2127()
NegatedAtom o2127()
end_variable
begin_variable
var160
-1
2
Atom o2124()
NegatedAtom o2124()
end_variable
begin_variable
var161
-1
2
Atom o2126()
NegatedAtom o2126()
end_variable
begin_variable
var162
-1
2
Atom o2195()
NegatedAtom o2195()
end_variable
begin_variable
var163
-1
2
Atom o2196()
NegatedAtom o2196()
end_variable
begin_variable
var164
-1
2
Atom o3765()
NegatedAtom o3765()
end_variable
begin_variable
var165
-1
2
Atom o3507()
NegatedAtom o3507()
end_variable
begin_variable
var166
-1
2
Atom o640()
NegatedAtom o640()
end_variable
begin_variable
var167
-1
2
Atom o299()
NegatedAtom o299()
end_variable
begin_variable
var168
-1
2
Atom o301()
NegatedAtom o301()
end_variable
begin_variable
var169
-1
2
Atom o302()
NegatedAtom o302()
end_variable
begin_variable
var170
-1
2
Atom o3334()
NegatedAtom o3334()
end_variable
begin_variable
var171
-1
2
Atom o12()
NegatedAtom o12()
end_variable
begin_variable
var172
-1
2
Atom o3338()
NegatedAtom o3338()
end_variable
begin_variable
var173
-1
2
Atom o3792()
NegatedAtom o3792()
end_variable
begin_variable
var174
-1
2
Atom o1263()
NegatedAtom o1263()
end_variable
begin_variable
var175
-1
2
Atom o3503()
NegatedAtom o3503()
end_variable
begin_variable
var176
-1
2
Atom o3504()
NegatedAtom o3504()
end_variable
begin_variable
var177
-1
2
Atom o3506()
NegatedAtom o3506()
end_variable
begin_variable
var178
-1
2
Atom o203()
NegatedAtom o203()
end_variable
begin_variable
var179
-1
2
Atom o202()
NegatedAtom o202()
end_variable
begin_variable
var180
-1
2
Atom o1952()
NegatedAtom o1952()
end_variable
begin_variable
var181
-1
2
Atom o574()
NegatedAtom o574()
end_variable
begin_variable
var182
-1
2
Atom o3325()
NegatedAtom o3325()
end_variable
begin_variable
var183
-1
2
Atom o3326()
NegatedAtom o3326()
end_variable
begin_variable
var184
-1
2
Atom o3330()
NegatedAtom o3330()
end_variable
begin_variable
var185
-1
2
Atom o3331()
NegatedAtom o3331()
end_variable
begin_variable
var186
-1
2
Atom o1494()
NegatedAtom o1494()
end_variable
begin_variable
var187
-1
2
Atom o3333()
NegatedAtom o3333()
end_variable
begin_variable
var188
-1
2
Atom o234()
NegatedAtom o234()
end_variable
begin_variable
var189
-1
2
Atom o3505()
NegatedAtom o3505()
end_variable
begin_variable
var190
-1
2
Atom o3767()
NegatedAtom o3767()
end_variable
begin_variable
var191
-1
2
Atom o582()
NegatedAtom o582()
end_variable
begin_variable
var192
-1
2
Atom o2744()
NegatedAtom o2744()
end_variable
begin_variable
var193
-1
2
Atom o2745()
NegatedAtom o2745()
end_variable
begin_variable
var194
-1
2
Atom o335()
NegatedAtom o335()
end_variable
begin_variable
var195
-1
2
Atom o1260()
NegatedAtom o1260()
end_variable
begin_variable
var196
-1
2
Atom o1262()
NegatedAtom o1262()
end_variable
begin_variable
var197
-1
2
Atom o238()
NegatedAtom o238()
end_variable
begin_variable
var198
-1
2
Atom o311()
NegatedAtom o311()
end_variable
begin_variable
var199
-1
2
Atom o310()
NegatedAtom o310()
end_variable
begin_variable
var200
-1
2
Atom o312()
NegatedAtom o312()
end_variable
begin_variable
var201
-1
2
Atom o516()
NegatedAtom o516()
end_variable
begin_variable
var202
-1
2
Atom o1267()
NegatedAtom o1267()
end_variable
begin_variable
var203
-1
2
Atom o1264()
NegatedAtom o1264()
end_variable
begin_variable
var204
-1
2
Atom o1269()
NegatedAtom o1269()
end_variable
begin_variable
var205
-1
2
Atom o1261()
NegatedAtom o1261()
end_variable
begin_variable
var206
-1
2
Atom o1270()
NegatedAtom o1270()
end_variable
begin_variable
var207
-1
2
Atom o1271()
NegatedAtom o1271()
end_variable
begin_variable
var208
-1
2
Atom o308()
NegatedAtom o308()
end_variable
begin_variable
var209
-1
2
Atom o220()
NegatedAtom o220()
end_variable
begin_variable
var210
-1
2
Atom o1041()
NegatedAtom o1041()
end_variable
begin_variable
var211
-1
2
Atom o223()
NegatedAtom o223()
end_variable
begin_variable
var212
-1
2
Atom o297()
NegatedAtom o297()
end_variable
begin_variable
var213
-1
2
Atom o298()
NegatedAtom o298()
end_variable
begin_variable
var214
-1
2
Atom o305()
NegatedAtom o305()
end_variable
begin_variable
var215
-1
2
Atom o306()
NegatedAtom o306()
end_variable
begin_variable
var216
-1
2
Atom o296()
NegatedAtom o296()
end_variable
begin_variable
var217
-1
2
Atom o307()
NegatedAtom o307()
end_variable
begin_variable
var218
-1
2
Atom o573()
NegatedAtom o573()
end_variable
begin_variable
var219
-1
2
Atom o572()
NegatedAtom o572()
end_variable
begin_variable
var220
-1
2
Atom o73()
NegatedAtom o73()
end_variable
begin_variable
var221
-1
2
Atom o74()
NegatedAtom o74()
end_variable
begin_variable
var222
-1
2
Atom o2293()
NegatedAtom o2293()
end_variable
begin_variable
var223
-1
2
Atom o3766()
NegatedAtom o3766()
end_variable
begin_variable
var224
-1
2
Atom o3757()
NegatedAtom o3757()
end_variable
begin_variable
var225
-1
2
Atom o3768()
NegatedAtom o3768()
end_variable
begin_variable
var226
-1
2
Atom o3769()
NegatedAtom o3769()
end_variable
begin_variable
var227
-1
2
Atom o3770()
NegatedAtom o3770()
end_variable
begin_variable
var228
-1
2
Atom o3756()
NegatedAtom o3756()
end_variable
begin_variable
var229
-1
2
Atom o3758()
NegatedAtom o3758()
end_variable
begin_variable
var230
-1
2
Atom o3771()
NegatedAtom o3771()
end_variable
begin_variable
var231
-1
2
Atom o3775()
NegatedAtom o3775()
end_variable
begin_variable
var232
-1
2
Atom o3772()
NegatedAtom o3772()
end_variable
begin_variable
var233
-1
2
Atom o3776()
NegatedAtom o3776()
end_variable
begin_variable
var234
-1
2
Atom o3779()
NegatedAtom o3779()
end_variable
begin_variable
var235
-1
2
Atom o3781()
NegatedAtom o3781()
end_variable
begin_variable
var236
-1
2
Atom o3782()
NegatedAtom o3782()
end_variable
begin_variable
var237
-1
2
Atom o3784()
NegatedAtom o3784()
end_variable
begin_variable
var238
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
238 0
end_goal
260
begin_operator
fu1055-pour 
0
1
0 194 -1 0
1
end_operator
begin_operator
fu1071-pour 
0
1
0 127 -1 0
1
end_operator
begin_operator
fu1072-pour 
0
4
0 126 0 1
0 125 0 1
0 127 0 1
0 128 -1 0
1
end_operator
begin_operator
fu1073-pour 
0
4
0 128 0 1
0 129 0 1
0 130 0 1
0 131 -1 0
1
end_operator
begin_operator
fu1074-scoop 
0
2
0 132 -1 0
0 133 -1 0
1
end_operator
begin_operator
fu1075-pour 
0
4
0 131 0 1
0 132 0 1
0 133 0 1
0 134 -1 0
1
end_operator
begin_operator
fu1076-grate 
0
2
0 134 0 1
0 135 -1 0
1
end_operator
begin_operator
fu1078-pour 
0
2
0 135 0 1
0 136 -1 0
1
end_operator
begin_operator
fu1079-pour 
0
2
0 136 0 1
0 137 -1 0
1
end_operator
begin_operator
fu1080-pour 
0
2
0 137 0 1
0 138 -1 0
1
end_operator
begin_operator
fu1081-pour 
0
2
0 138 0 1
0 155 -1 0
1
end_operator
begin_operator
fu1082-pour 
0
4
0 179 0 1
0 155 0 1
0 157 -1 0
0 156 0 1
1
end_operator
begin_operator
fu1083-stir 
0
3
0 157 0 1
0 160 -1 0
0 158 -1 0
1
end_operator
begin_operator
fu1084-crack 
0
3
0 160 0 1
0 158 0 1
0 161 -1 0
1
end_operator
begin_operator
fu1085-cook 
1
161 0
1
0 159 -1 0
1
end_operator
begin_operator
fu1086-scoop-and-pour 
0
4
0 171 -1 0
0 160 -1 0
0 161 0 1
0 159 0 1
1
end_operator
begin_operator
fu1120-crack 
0
1
0 171 -1 0
1
end_operator
begin_operator
fu1132-pour 
0
1
0 194 -1 0
1
end_operator
begin_operator
fu1133-put-inside 
0
3
0 162 -1 0
0 163 -1 0
0 194 0 1
1
end_operator
begin_operator
fu1135-remove 
0
3
0 162 0 1
0 163 0 1
0 194 -1 0
1
end_operator
begin_operator
fu1178-pick-and-place 
0
1
0 83 -1 0
1
end_operator
begin_operator
fu1201-scoop-and-pour 
0
3
0 48 0 1
0 51 -1 0
0 222 -1 0
1
end_operator
begin_operator
fu1207-peel 
0
1
0 46 -1 0
1
end_operator
begin_operator
fu1208-pick-and-place 
0
3
0 83 -1 0
0 46 0 1
0 47 -1 0
1
end_operator
begin_operator
fu1209-chop 
0
2
0 47 0 1
0 81 -1 0
1
end_operator
begin_operator
fu1210-scoop-and-pour 
0
3
0 83 0 1
0 81 0 1
0 103 -1 0
1
end_operator
begin_operator
fu1216-pick-and-place 
0
2
0 38 -1 0
0 39 -1 0
1
end_operator
begin_operator
fu1217-break 
0
3
0 38 0 1
0 39 0 1
0 40 -1 0
1
end_operator
begin_operator
fu1218-pick-and-place 
0
4
0 40 0 1
0 43 -1 0
0 42 -1 0
0 41 0 1
1
end_operator
begin_operator
fu1219-press 
0
3
0 43 0 1
0 42 0 1
0 44 -1 0
1
end_operator
begin_operator
fu1220-drain 
0
3
0 43 0 1
0 44 0 1
0 45 -1 0
1
end_operator
begin_operator
fu1221-crack 
0
2
0 45 0 1
0 197 -1 0
1
end_operator
begin_operator
fu124-pour 
0
2
0 25 -1 0
0 26 -1 0
1
end_operator
begin_operator
fu125-sift 
0
4
0 211 -1 0
0 25 0 1
0 26 0 1
0 216 -1 0
1
end_operator
begin_operator
fu126-scoop 
0
4
0 211 0 1
0 216 0 1
0 212 -1 0
0 213 -1 0
1
end_operator
begin_operator
fu127-crack 
0
2
0 152 -1 0
0 167 -1 0
1
end_operator
begin_operator
fu1279-peel 
0
1
0 28 -1 0
1
end_operator
begin_operator
fu128-stir 
1
167 0
2
0 152 0 1
0 168 -1 0
1
end_operator
begin_operator
fu1280-pick-and-place 
0
3
0 83 -1 0
0 82 -1 0
0 28 0 1
1
end_operator
begin_operator
fu1281-cut 
0
3
0 83 0 1
0 82 0 1
0 85 -1 0
1
end_operator
begin_operator
fu1282-pick-and-place 
0
3
0 83 0 1
0 86 -1 0
0 85 0 1
1
end_operator
begin_operator
fu1287-cut 
0
2
0 105 0 1
0 107 -1 0
1
end_operator
begin_operator
fu1288-pick-and-place 
0
4
0 105 0 1
0 107 0 1
0 129 -1 0
0 130 -1 0
1
end_operator
begin_operator
fu129-sprinkle 
0
4
0 188 0 1
0 167 0 1
0 168 0 1
0 169 -1 0
1
end_operator
begin_operator
fu1295-pour 
0
2
0 220 -1 0
0 221 -1 0
1
end_operator
begin_operator
fu1296-pour 
0
1
0 188 -1 0
1
end_operator
begin_operator
fu130-pour 
0
3
0 169 0 1
0 148 0 1
0 149 -1 0
1
end_operator
begin_operator
fu131-mix 
0
3
0 149 0 1
0 214 -1 0
0 215 -1 0
1
end_operator
begin_operator
fu132-pour 
0
6
0 216 -1 0
0 212 0 1
0 213 0 1
0 214 0 1
0 215 0 1
0 217 -1 0
1
end_operator
begin_operator
fu133-stir 
0
4
0 216 0 1
0 215 0 1
0 217 0 1
0 208 -1 0
1
end_operator
begin_operator
fu134-scoop 
0
4
0 211 0 1
0 216 0 1
0 199 -1 0
0 198 -1 0
1
end_operator
begin_operator
fu135-pour 
0
5
0 216 -1 0
0 208 0 1
0 199 0 1
0 198 0 1
0 200 -1 0
1
end_operator
begin_operator
fu136-stir 
0
3
0 216 0 1
0 208 -1 0
0 200 0 1
1
end_operator
begin_operator
fu1397-shake 
0
1
0 140 -1 0
1
end_operator
begin_operator
fu1408-crack 
0
1
0 27 -1 0
1
end_operator
begin_operator
fu1409-pour 
0
3
0 152 -1 0
0 27 0 1
0 167 -1 0
1
end_operator
begin_operator
fu1410-pour 
0
3
0 152 0 1
0 153 -1 0
0 148 0 1
1
end_operator
begin_operator
fu1411-mix 
0
2
0 153 0 1
0 214 -1 0
1
end_operator
begin_operator
fu1430-scoop 
0
2
0 192 -1 0
0 193 -1 0
1
end_operator
begin_operator
fu147-crack 
0
3
0 14 -1 0
0 15 -1 0
0 16 -1 0
1
end_operator
begin_operator
fu1482-squeeze 
0
3
0 78 0 1
0 79 -1 0
0 80 -1 0
1
end_operator
begin_operator
fu1483-pour 
0
3
0 104 -1 0
0 79 0 1
0 80 0 1
1
end_operator
begin_operator
fu1486-pour-and-scrape 
0
3
0 57 0 1
0 58 0 1
0 60 -1 0
1
end_operator
begin_operator
fu1566-pick-and-place 
0
2
0 23 -1 0
0 19 -1 0
1
end_operator
begin_operator
fu1567-cut 
0
2
0 19 0 1
0 20 -1 0
1
end_operator
begin_operator
fu1568-pull-apart 
0
2
0 20 0 1
0 21 -1 0
1
end_operator
begin_operator
fu1569-peel 
0
2
0 21 0 1
0 22 -1 0
1
end_operator
begin_operator
fu158-pour 
0
2
0 209 -1 0
0 151 -1 0
1
end_operator
begin_operator
fu159-crack 
0
2
0 152 -1 0
0 151 0 1
1
end_operator
begin_operator
fu1618-cut-open 
0
1
0 18 -1 0
1
end_operator
begin_operator
fu1619-pick-and-place 
0
3
0 36 -1 0
0 18 0 1
0 29 -1 0
1
end_operator
begin_operator
fu1620-put-inside 
0
3
0 163 -1 0
0 36 0 1
0 31 -1 0
1
end_operator
begin_operator
fu1621-defrost 
0
3
0 29 0 1
0 31 0 1
0 33 -1 0
1
end_operator
begin_operator
fu1622-remove 
0
2
0 36 -1 0
0 31 0 1
1
end_operator
begin_operator
fu1623-pick-and-place 
0
4
0 36 0 1
0 33 0 1
0 37 -1 0
0 35 -1 0
1
end_operator
begin_operator
fu1624-peel 
0
2
0 35 0 1
0 32 -1 0
1
end_operator
begin_operator
fu1625-wash 
0
2
0 32 0 1
0 30 -1 0
1
end_operator
begin_operator
fu1626-pick-and-place 
0
3
0 37 -1 0
0 32 -1 0
0 30 0 1
1
end_operator
begin_operator
fu1627-dice 
0
2
0 32 0 1
0 34 -1 0
1
end_operator
begin_operator
fu1628-pick-and-place 
0
3
0 36 -1 0
0 37 0 1
0 34 0 1
1
end_operator
begin_operator
fu163-fill 
0
3
0 179 -1 0
0 156 -1 0
0 11 0 1
1
end_operator
begin_operator
fu1679-pick-and-place 
0
3
0 115 -1 0
0 90 0 1
0 110 -1 0
1
end_operator
begin_operator
fu1680-cut-off-ends 
0
3
0 115 0 1
0 110 0 1
0 113 -1 0
1
end_operator
begin_operator
fu1681-peel 
0
2
0 113 0 1
0 114 -1 0
1
end_operator
begin_operator
fu1682-pick-and-place 
0
2
0 114 0 1
0 111 -1 0
1
end_operator
begin_operator
fu1686-pick-and-place 
0
3
0 115 -1 0
0 114 -1 0
0 111 0 1
1
end_operator
begin_operator
fu1706-chop 
0
2
0 116 -1 0
0 112 0 1
1
end_operator
begin_operator
fu1744-peel 
0
1
0 121 -1 0
1
end_operator
begin_operator
fu1745-pick-and-place 
0
3
0 121 0 1
0 122 -1 0
0 123 -1 0
1
end_operator
begin_operator
fu1746-chop 
0
3
0 122 0 1
0 123 0 1
0 124 -1 0
1
end_operator
begin_operator
fu1747-pour 
0
3
0 126 -1 0
0 123 0 1
0 124 0 1
1
end_operator
begin_operator
fu1760-pour 
0
2
0 209 -1 0
0 211 -1 0
1
end_operator
begin_operator
fu1761-pour 
0
1
0 148 -1 0
1
end_operator
begin_operator
fu1765-pour 
0
2
0 182 -1 0
0 183 -1 0
1
end_operator
begin_operator
fu1766-remove 
0
1
0 17 -1 0
1
end_operator
begin_operator
fu1767-scoop 
0
3
0 17 0 1
0 184 -1 0
0 185 -1 0
1
end_operator
begin_operator
fu1768-scrape 
0
6
0 186 -1 0
0 182 0 1
0 183 0 1
0 184 0 1
0 185 0 1
0 187 -1 0
1
end_operator
begin_operator
fu1769-pour 
0
3
0 188 0 1
0 187 0 1
0 170 -1 0
1
end_operator
begin_operator
fu1770-mix 
1
170 0
1
0 185 0 1
1
end_operator
begin_operator
fu1771-pour 
0
1
0 142 -1 0
1
end_operator
begin_operator
fu1772-pour 
0
3
0 142 0 1
0 170 0 1
0 172 -1 0
1
end_operator
begin_operator
fu1774-pour 
1
171 0
2
0 197 0 1
0 172 0 1
1
end_operator
begin_operator
fu1840-peel 
0
1
0 46 -1 0
1
end_operator
begin_operator
fu1841-pick-and-place 
0
2
0 46 0 1
0 47 -1 0
1
end_operator
begin_operator
fu1872-crack 
0
2
0 175 -1 0
0 176 -1 0
1
end_operator
begin_operator
fu1873-pour 
0
6
0 192 0 1
0 193 0 1
0 175 0 1
0 176 0 1
0 189 -1 0
0 177 -1 0
1
end_operator
begin_operator
fu1874-pour 
0
3
0 188 0 1
0 189 0 1
0 165 -1 0
1
end_operator
begin_operator
fu1875-shake 
0
2
0 165 0 1
0 154 -1 0
1
end_operator
begin_operator
fu1876-pour 
0
3
0 199 0 1
0 150 -1 0
0 154 0 1
1
end_operator
begin_operator
fu1892-scoop 
0
2
0 12 -1 0
0 13 -1 0
1
end_operator
begin_operator
fu1906-pour 
0
4
0 51 -1 0
0 222 -1 0
0 12 0 1
0 13 0 1
1
end_operator
begin_operator
fu194-beat 
0
5
0 167 -1 0
0 14 0 1
0 15 0 1
0 16 0 1
0 141 -1 0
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
fu2025-grate 
0
3
0 86 -1 0
0 87 -1 0
0 46 0 1
1
end_operator
begin_operator
fu2026-pour 
0
4
0 86 0 1
0 87 0 1
0 88 -1 0
0 89 -1 0
1
end_operator
begin_operator
fu2027-pour 
0
4
0 103 -1 0
0 88 0 1
0 89 0 1
0 228 -1 0
1
end_operator
begin_operator
fu2028-pour 
0
4
0 103 0 1
0 104 0 1
0 224 -1 0
0 229 -1 0
1
end_operator
begin_operator
fu2029-scoop-and-pour 
0
2
0 48 -1 0
0 49 -1 0
1
end_operator
begin_operator
fu2030-scoop-and-pour 
0
2
0 50 -1 0
0 52 -1 0
1
end_operator
begin_operator
fu2031-pour 
0
2
0 220 -1 0
0 221 -1 0
1
end_operator
begin_operator
fu2032-pour-and-scrape 
0
4
0 48 0 1
0 51 -1 0
0 222 -1 0
0 49 0 1
1
end_operator
begin_operator
fu2033-pour-and-scrape 
0
5
0 50 0 1
0 51 0 1
0 52 0 1
0 164 -1 0
0 223 -1 0
1
end_operator
begin_operator
fu2034-pour 
0
4
0 164 0 1
0 190 -1 0
0 220 0 1
0 221 0 1
1
end_operator
begin_operator
fu2035-pour 
0
3
0 188 0 1
0 190 0 1
0 225 -1 0
1
end_operator
begin_operator
fu2036-mix 
0
4
0 222 0 1
0 223 0 1
0 225 0 1
0 226 -1 0
1
end_operator
begin_operator
fu2037-scoop-and-pour 
0
5
0 224 0 1
0 225 0 1
0 226 0 1
0 227 -1 0
0 230 -1 0
1
end_operator
begin_operator
fu2038-mix 
0
5
0 228 0 1
0 229 0 1
0 227 0 1
0 230 0 1
0 232 -1 0
1
end_operator
begin_operator
fu2039-pour 
0
3
0 227 0 1
0 231 -1 0
0 233 -1 0
1
end_operator
begin_operator
fu2040-pour-and-scrape 
0
2
0 231 0 1
0 234 -1 0
1
end_operator
begin_operator
fu2041-mix 
0
5
0 232 0 1
0 233 0 1
0 234 0 1
0 235 -1 0
0 236 -1 0
1
end_operator
begin_operator
fu2042-scoop-and-pour 
0
3
0 235 0 1
0 236 0 1
0 237 -1 0
1
end_operator
begin_operator
fu2045-mix 
1
171 0
1
0 197 0 1
1
end_operator
begin_operator
fu2046-pour 
0
2
0 171 0 1
0 173 -1 0
1
end_operator
begin_operator
fu2095-crack 
0
2
0 171 -1 0
0 197 -1 0
1
end_operator
begin_operator
fu2096-mix 
1
171 0
1
0 197 0 1
1
end_operator
begin_operator
fu2125-pour 
0
1
0 143 -1 0
1
end_operator
begin_operator
fu2126-pour 
0
3
0 180 0 1
0 143 0 1
0 221 -1 0
1
end_operator
begin_operator
fu2141-pour 
0
2
0 171 0 1
0 173 -1 0
1
end_operator
begin_operator
fu2142-mix 
0
3
0 197 0 1
0 214 -1 0
0 173 0 1
1
end_operator
begin_operator
fu2155-scoop 
0
3
0 212 -1 0
0 150 0 1
0 201 -1 0
1
end_operator
begin_operator
fu2156-pour 
0
4
0 209 -1 0
0 211 -1 0
0 212 0 1
0 201 0 1
1
end_operator
begin_operator
fu2157-scoop 
0
3
0 192 -1 0
0 193 -1 0
0 177 0 1
1
end_operator
begin_operator
fu2158-pour 
0
4
0 211 0 1
0 192 0 1
0 193 0 1
0 221 -1 0
1
end_operator
begin_operator
fu2165-stir 
1
171 0
1
0 197 0 1
1
end_operator
begin_operator
fu225-pour 
0
2
0 212 -1 0
0 201 -1 0
1
end_operator
begin_operator
fu226-pour 
0
3
0 212 0 1
0 151 -1 0
0 201 0 1
1
end_operator
begin_operator
fu2288-chop 
0
1
0 69 -1 0
1
end_operator
begin_operator
fu2289-pick-and-place 
0
3
0 69 0 1
0 72 0 1
0 74 -1 0
1
end_operator
begin_operator
fu231-remove 
0
1
0 4 -1 0
1
end_operator
begin_operator
fu2315-pour 
0
2
0 57 -1 0
0 55 -1 0
1
end_operator
begin_operator
fu2316-rinse 
0
4
0 57 0 1
0 58 -1 0
0 55 0 1
0 56 0 1
1
end_operator
begin_operator
fu2317-pour 
0
2
0 54 -1 0
0 59 -1 0
1
end_operator
begin_operator
fu2318-rinse 
0
4
0 54 0 1
0 59 0 1
0 61 -1 0
0 56 0 1
1
end_operator
begin_operator
fu2319-pick-and-place 
0
1
0 23 -1 0
1
end_operator
begin_operator
fu2320-cut 
0
1
0 9 -1 0
1
end_operator
begin_operator
fu2321-pull-apart 
0
2
0 9 0 1
0 10 -1 0
1
end_operator
begin_operator
fu2322-peel 
0
2
0 22 -1 0
0 10 0 1
1
end_operator
begin_operator
fu2323-dice 
0
2
0 22 0 1
0 24 -1 0
1
end_operator
begin_operator
fu2324-pick-and-place 
0
4
0 91 -1 0
0 23 0 1
0 24 0 1
0 92 -1 0
1
end_operator
begin_operator
fu2325-pick-and-place 
0
2
0 7 -1 0
0 5 -1 0
1
end_operator
begin_operator
fu2326-peel 
0
2
0 5 0 1
0 6 -1 0
1
end_operator
begin_operator
fu2327-dice 
0
2
0 6 0 1
0 8 -1 0
1
end_operator
begin_operator
fu2328-pick-and-place 
0
4
0 7 0 1
0 8 0 1
0 95 -1 0
0 96 -1 0
1
end_operator
begin_operator
fu2329-pour 
0
2
0 100 -1 0
0 101 -1 0
1
end_operator
begin_operator
fu2330-pour 
0
1
0 104 -1 0
1
end_operator
begin_operator
fu2331-pour-and-scrape 
0
3
0 57 0 1
0 58 0 1
0 60 -1 0
1
end_operator
begin_operator
fu2332-sprinkle 
0
4
0 60 0 1
0 59 0 1
0 61 0 1
0 93 -1 0
1
end_operator
begin_operator
fu2333-pour-and-scrape 
0
4
0 91 0 1
0 92 0 1
0 93 0 1
0 94 -1 0
1
end_operator
begin_operator
fu2334-pour-and-scrape 
0
4
0 95 0 1
0 96 0 1
0 94 0 1
0 97 -1 0
1
end_operator
begin_operator
fu2335-pour 
0
3
0 98 0 1
0 97 0 1
0 99 -1 0
1
end_operator
begin_operator
fu2336-pour 
0
4
0 100 0 1
0 101 0 1
0 99 0 1
0 102 -1 0
1
end_operator
begin_operator
fu2337-pour 
0
3
0 104 0 1
0 229 -1 0
0 102 0 1
1
end_operator
begin_operator
fu234-turn-on 
0
1
0 179 -1 0
1
end_operator
begin_operator
fu260-pick-and-place 
0
2
0 194 -1 0
0 219 -1 0
1
end_operator
begin_operator
fu261-pour 
0
4
0 194 0 1
0 218 -1 0
0 220 0 1
0 221 0 1
1
end_operator
begin_operator
fu262-mix 
0
4
0 219 0 1
0 218 0 1
0 181 -1 0
0 221 0 1
1
end_operator
begin_operator
fu263-beat 
0
2
0 181 0 1
0 145 -1 0
1
end_operator
begin_operator
fu267-crack 
0
1
0 144 -1 0
1
end_operator
begin_operator
fu268-pour 
0
4
0 197 -1 0
0 145 0 1
0 144 0 1
0 191 -1 0
1
end_operator
begin_operator
fu269-beat 
0
5
0 197 0 1
0 214 -1 0
0 219 0 1
0 191 0 1
0 221 0 1
1
end_operator
begin_operator
fu291-pick-and-place 
0
1
0 72 -1 0
1
end_operator
begin_operator
fu292-slice 
0
1
0 73 -1 0
1
end_operator
begin_operator
fu293-pick-and-place 
0
4
0 72 0 1
0 73 0 1
0 74 -1 0
0 75 -1 0
1
end_operator
begin_operator
fu298-pour 
0
1
0 166 -1 0
1
end_operator
begin_operator
fu299-pour 
0
4
0 209 0 1
0 211 0 1
0 201 -1 0
0 166 0 1
1
end_operator
begin_operator
fu311-roll 
0
1
0 1 -1 0
1
end_operator
begin_operator
fu320-cut 
0
2
0 78 -1 0
0 1 0 1
1
end_operator
begin_operator
fu321-squeeze 
0
2
0 78 0 1
0 80 -1 0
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
0 115 0 1
0 116 -1 0
1
end_operator
begin_operator
fu42-pour 
0
4
0 115 0 1
0 116 0 1
0 126 -1 0
0 125 -1 0
1
end_operator
begin_operator
fu422-pick-and-place 
0
3
0 115 -1 0
0 0 0 1
0 112 -1 0
1
end_operator
begin_operator
fu423-chop 
0
3
0 115 0 1
0 116 -1 0
0 112 0 1
1
end_operator
begin_operator
fu424-pour 
0
4
0 115 0 1
0 116 0 1
0 126 -1 0
0 125 -1 0
1
end_operator
begin_operator
fu446-turn-on 
0
1
0 11 -1 0
1
end_operator
begin_operator
fu447-fill 
0
2
0 11 0 1
0 41 -1 0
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
0 115 0 1
0 116 0 1
0 126 -1 0
0 125 -1 0
1
end_operator
begin_operator
fu491-open 
0
1
0 117 -1 0
1
end_operator
begin_operator
fu492-scrape 
0
2
0 117 0 1
0 118 -1 0
1
end_operator
begin_operator
fu493-pick-and-place 
0
3
0 109 0 1
0 121 -1 0
0 126 -1 0
1
end_operator
begin_operator
fu494-pour 
0
1
0 140 -1 0
1
end_operator
begin_operator
fu495-pour 
0
2
0 108 0 1
0 119 -1 0
1
end_operator
begin_operator
fu496-scoop-and-pour 
0
3
0 118 0 1
0 119 0 1
0 120 -1 0
1
end_operator
begin_operator
fu497-pour 
0
4
0 121 0 1
0 120 0 1
0 139 -1 0
0 126 0 1
1
end_operator
begin_operator
fu498-pour 
0
3
0 139 0 1
0 146 -1 0
0 140 0 1
1
end_operator
begin_operator
fu499-pour 
0
4
0 146 0 1
0 210 -1 0
0 220 0 1
0 221 0 1
1
end_operator
begin_operator
fu5-crack 
0
2
0 171 -1 0
0 152 -1 0
1
end_operator
begin_operator
fu520-pour 
0
1
0 148 -1 0
1
end_operator
begin_operator
fu543-turn-on 
0
1
0 56 -1 0
1
end_operator
begin_operator
fu544-fill 
0
2
0 178 -1 0
0 56 0 1
1
end_operator
begin_operator
fu56-pick-and-place 
0
1
0 105 -1 0
1
end_operator
begin_operator
fu57-pick-and-place 
0
2
0 105 0 1
0 106 -1 0
1
end_operator
begin_operator
fu579-pour 
0
2
0 179 -1 0
0 156 -1 0
1
end_operator
begin_operator
fu58-cut 
0
2
0 106 0 1
0 107 -1 0
1
end_operator
begin_operator
fu611-scrape 
0
4
0 195 -1 0
0 205 -1 0
0 194 0 1
0 219 0 1
1
end_operator
begin_operator
fu612-pour 
0
5
0 210 -1 0
0 195 0 1
0 196 -1 0
0 220 0 1
0 221 0 1
1
end_operator
begin_operator
fu613-pour 
0
5
0 171 0 1
0 196 0 1
0 174 -1 0
0 203 -1 0
0 197 0 1
1
end_operator
begin_operator
fu614-pour 
0
3
0 174 0 1
0 202 -1 0
0 204 -1 0
1
end_operator
begin_operator
fu615-blend 
0
7
0 210 0 1
0 205 0 1
0 203 0 1
0 202 0 1
0 204 0 1
0 206 -1 0
0 207 -1 0
1
end_operator
begin_operator
fu616-detach 
0
2
0 206 0 1
0 147 -1 0
1
end_operator
begin_operator
fu617-pour 
0
3
0 207 0 1
0 147 0 1
0 214 -1 0
1
end_operator
begin_operator
fu618-pour 
0
4
0 209 0 1
0 211 0 1
0 214 0 1
0 217 -1 0
1
end_operator
begin_operator
fu66-cut 
0
1
0 78 -1 0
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
0 108 -1 0
0 2 0 1
0 3 0 1
1
end_operator
begin_operator
fu729-scoop-and-pour 
0
2
0 186 0 1
0 194 -1 0
1
end_operator
begin_operator
fu738-take-apart 
0
1
0 90 -1 0
1
end_operator
begin_operator
fu739-peel 
0
2
0 109 -1 0
0 90 0 1
1
end_operator
begin_operator
fu740-pick-and-place 
0
3
0 109 0 1
0 115 -1 0
0 122 -1 0
1
end_operator
begin_operator
fu768-slice 
0
3
0 83 0 1
0 82 0 1
0 84 -1 0
1
end_operator
begin_operator
fu769-pick-and-place 
0
3
0 83 0 1
0 84 0 1
0 86 -1 0
1
end_operator
begin_operator
fu785-pick-and-place 
0
1
0 72 -1 0
1
end_operator
begin_operator
fu786-slice 
0
2
0 72 0 1
0 73 -1 0
1
end_operator
begin_operator
fu787-pick-and-place 
0
4
0 72 0 1
0 73 0 1
0 74 -1 0
0 75 -1 0
1
end_operator
begin_operator
fu820-beat 
0
5
0 167 -1 0
0 14 0 1
0 15 0 1
0 16 0 1
0 141 -1 0
1
end_operator
begin_operator
fu845-tear-apart 
0
2
0 67 -1 0
0 53 -1 0
1
end_operator
begin_operator
fu884-pick-and-place 
0
3
0 219 -1 0
0 218 -1 0
0 220 0 1
1
end_operator
begin_operator
fu885-blend 
1
218 0
2
0 219 0 1
0 221 0 1
1
end_operator
begin_operator
fu886-crack 
0
2
0 197 -1 0
0 218 0 1
1
end_operator
begin_operator
fu887-blend 
1
191 0
1
0 197 0 1
1
end_operator
begin_operator
fu908-pour 
0
2
0 98 -1 0
0 4 0 1
1
end_operator
begin_operator
fu91-pour 
1
220 0
1
0 221 0 1
1
end_operator
begin_operator
fu926-wash 
0
3
0 53 0 1
0 64 -1 0
0 56 0 1
1
end_operator
begin_operator
fu927-place 
0
2
0 64 0 1
0 65 -1 0
1
end_operator
begin_operator
fu928-pick-and-place 
0
3
0 67 -1 0
0 65 0 1
0 66 -1 0
1
end_operator
begin_operator
fu929-chop 
0
2
0 66 0 1
0 68 -1 0
1
end_operator
begin_operator
fu930-pour-and-scrape 
0
3
0 67 0 1
0 68 0 1
0 70 -1 0
1
end_operator
begin_operator
fu931-pour 
0
4
0 72 -1 0
0 73 -1 0
0 74 0 1
0 75 0 1
1
end_operator
begin_operator
fu932-dice 
0
2
0 71 -1 0
0 73 0 1
1
end_operator
begin_operator
fu933-pour-and-scrape 
0
4
0 70 0 1
0 71 0 1
0 76 -1 0
0 72 0 1
1
end_operator
begin_operator
fu934-wash 
0
2
0 62 -1 0
0 56 0 1
1
end_operator
begin_operator
fu935-pick-and-place 
0
3
0 83 -1 0
0 62 0 1
0 63 -1 0
1
end_operator
begin_operator
fu936-cut 
0
2
0 63 0 1
0 77 -1 0
1
end_operator
begin_operator
fu937-grate 
0
3
0 76 0 1
0 77 0 1
0 87 -1 0
1
end_operator
begin_operator
fu974-crack 
0
1
0 14 -1 0
1
end_operator
begin_operator
fu975-beat 
0
2
0 14 0 1
0 141 -1 0
1
end_operator
begin_operator
fu976-pour 
0
3
0 153 -1 0
0 167 0 1
0 141 0 1
1
end_operator
begin_operator
fu994-pour 
0
5
0 180 -1 0
0 179 0 1
0 178 0 1
0 220 0 1
0 221 0 1
1
end_operator
begin_operator
reach_goal0 
1
237 0
1
0 238 -1 0
1
end_operator
0
