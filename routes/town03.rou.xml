<?xml version="1.0" encoding="UTF-8"?>
<!-- route pools for networks/town03/town03.net.xml, made by egads routes (seed 2026) -->
<routes>
    <route id="bg_0" edges="c2_c1 c1_c0 c0_b0"/>
    <route id="bg_1" edges="five_a5 a5_a6 a6_w6 w6_w5"/>
    <route id="bg_2" edges="w2_w1 w1_a1 a1_b1 b1_c1"/>
    <route id="bg_3" edges="c5_c6 c6_d6 d6_d5 d5_c5"/>
    <route id="bg_4" edges="f3_e3 e3_d3 d3_d2 d2_d1"/>
    <route id="bg_5" edges="d4_d5 d5_d6 d6_f6"/>
    <route id="bg_6" edges="c5_d5 d5_e5 e5_e4 e4_e3"/>
    <route id="bg_7" edges="d5_d4 d4_e4 e4_e5 e5_d5 d5_d6"/>
    <route id="bg_8" edges="c6_c5 c5_d5 d5_d4 d4_d3"/>
    <route id="bg_9" edges="tun_s_tun_n tun_n_e2 e2_f2 f2_f1"/>
    <route id="bg_10" edges="a4_w4 w4_w5 w5_a5 a5_a4"/>
    <route id="bg_11" edges="e5_e4 e4_f4 f4_f3 f3_f2"/>
    <route id="bg_12" edges="a6_w6 w6_w5 w5_w4 w4_a4"/>
    <route id="bg_13" edges="tun_n_e2 e2_f2 f2_f3 f3_e3 e3_e4"/>
    <route id="bg_14" edges="b3_b4 b4_five five_a5 a5_a4"/>
    <route id="bg_15" edges="f6_d6 d6_c6 c6_b6"/>
    <route id="bg_16" edges="d5_d6 d6_c6 c6_c5 c5_d5"/>
    <route id="bg_17" edges="d3_d2 d2_e2 e2_f2 f2_f1"/>
    <route id="bg_18" edges="f1_f2 f2_e2 e2_e3 e3_e4"/>
    <route id="bg_19" edges="w5_w4 w4_a4 a4_a3 a3_b3"/>
    <route id="bg_20" edges="d5_e5 e5_e4 e4_e3 e3_e2"/>
    <route id="bg_21" edges="w5_a5 a5_a6 a6_w6 w6_w5"/>
    <route id="bg_22" edges="d5_c5 c5_c6 c6_d6 d6_f6"/>
    <route id="bg_23" edges="f1_f0 f0_e0 e0_c0"/>
    <route id="bg_24" edges="c4_rN rN_rNW rNW_rW rW_rS rS_c2 c2_c1 c1_c0"/>
    <route id="bg_25" edges="a5_a4 a4_w4 w4_w3 w3_w2"/>
    <route id="bg_26" edges="rN_c4 c4_d4 d4_d3 d3_e3 e3_f3"/>
    <route id="bg_27" edges="a1_b1 b1_b0 b0_w1"/>
    <route id="bg_28" edges="e3_e4 e4_d4 d4_d5 d5_d6"/>
    <route id="bg_29" edges="d3_e3 e3_e4 e4_f4 f4_f5"/>
    <route id="bg_30" edges="f6_d6 d6_c6 c6_b6"/>
    <route id="bg_31" edges="w3_w2 w2_w1 w1_a1 a1_b1"/>
    <route id="bg_32" edges="a6_a5 a5_a4 a4_b4 b4_old4"/>
    <route id="bg_33" edges="d3_d2 d2_c2 c2_rS rS_rE rE_rN rN_c4"/>
    <route id="bg_34" edges="rNW_old4 old4_c4 c4_rN rN_rNW rNW_rW rW_rS rS_rE rE_rN rN_c4"/>
    <route id="bg_35" edges="c1_c0 c0_b0 b0_b1"/>
    <route id="bg_36" edges="b4_a4 a4_w4 w4_w3 w3_a3"/>
    <route id="bg_37" edges="a4_a5 a5_w5 w5_w6 w6_a6"/>
    <route id="bg_38" edges="c5_c4 c4_rN rN_rNW rNW_rW rW_b3 b3_a3"/>
    <route id="bg_39" edges="c1_d1 d1_f1 f1_f0"/>
    <route id="bg_40" edges="w3_w2 w2_w1 w1_b0"/>
    <route id="bg_41" edges="w6_w5 w5_a5 a5_a6 a6_w6"/>
    <route id="bg_42" edges="b3_b4 b4_a4 a4_a3 a3_w3"/>
    <route id="bg_43" edges="f3_f2 f2_e2 e2_e3 e3_e4"/>
    <route id="bg_44" edges="c0_b0 b0_w1"/>
    <route id="bg_45" edges="b1_a1 a1_a2 a2_b2 b2_b1"/>
    <route id="bg_46" edges="w3_a3 a3_a2 a2_a1 a1_b1"/>
    <route id="bg_47" edges="w2_a2 a2_a3 a3_w3 w3_w4"/>
    <route id="bg_48" edges="c4_d4 d4_d5 d5_e5 e5_f5"/>
    <route id="bg_49" edges="a3_b3 b3_b4 b4_five five_c5"/>
    <route id="bg_50" edges="e4_d4 d4_d3 d3_e3 e3_e4 e4_f4"/>
    <route id="bg_51" edges="w3_w2 w2_a2 a2_a3 a3_w3"/>
    <route id="bg_52" edges="a2_w2 w2_w3 w3_w4 w4_a4"/>
    <route id="bg_53" edges="d3_d4 d4_d5 d5_c5 c5_five"/>
    <route id="bg_54" edges="c5_c4 c4_rN rN_rNW rNW_old4 old4_c4 c4_d4"/>
    <route id="bg_55" edges="f6_f5 f5_f4"/>
    <route id="bg_56" edges="e0_tun_s tun_s_tun_n tun_n_e2 e2_e3 e3_d3"/>
    <route id="bg_57" edges="old4_five five_b6 b6_a6 a6_w6"/>
    <route id="bg_58" edges="a1_w1 w1_w2 w2_w3 w3_a3"/>
    <route id="bg_59" edges="a1_a2 a2_a3 a3_a4 a4_a5"/>
    <route id="bg_60" edges="f5_f4 f4_e4 e4_e3"/>
    <route id="bg_61" edges="rNW_rW rW_b3 b3_a3 a3_a4 a4_w4"/>
    <route id="bg_62" edges="a5_five five_c5 c5_c4 c4_old4"/>
    <route id="bg_63" edges="d6_d5 d5_e5 e5_e4 e4_f4"/>
    <route id="bg_64" edges="w1_w2 w2_a2 a2_a1 a1_w1"/>
    <route id="bg_65" edges="f6_d6 d6_c6 c6_c5"/>
    <route id="bg_66" edges="a4_a5 a5_five five_b6 b6_c6"/>
    <route id="bg_67" edges="c1_d1 d1_d2 d2_c2 c2_b2"/>
    <route id="bg_68" edges="c4_old4 old4_rNW rNW_rW rW_rS rS_rE rE_rN rN_c4 c4_d4"/>
    <route id="bg_69" edges="five_b4 b4_b3 b3_b2 b2_a2"/>
    <route id="bg_70" edges="b6_a6 a6_a5 a5_a4 a4_b4"/>
    <route id="bg_71" edges="e3_d3 d3_d2 d2_e2 e2_tun_n tun_n_tun_s"/>
    <route id="bg_72" edges="a5_a6 a6_b6 b6_c6"/>
    <route id="bg_73" edges="a1_w1 w1_b0"/>
    <route id="bg_74" edges="a3_a2 a2_a1 a1_b1 b1_c1"/>
    <route id="bg_75" edges="e5_f5 f5_f6 f6_d6"/>
    <route id="bg_76" edges="rW_rS rS_c2 c2_b2 b2_a2 a2_a1"/>
    <route id="bg_77" edges="b6_a6 a6_w6 w6_w5 w5_a5"/>
    <route id="bg_78" edges="tun_n_e2 e2_e3 e3_f3 f3_f4 f4_e4"/>
    <route id="bg_79" edges="b3_b2 b2_b1 b1_c1 c1_d1"/>
    <route id="bg_80" edges="w6_a6 a6_b6 b6_five five_c5"/>
    <route id="bg_81" edges="d5_d4 d4_c4 c4_rN rN_rNW rNW_old4"/>
    <route id="bg_82" edges="e2_tun_n tun_n_tun_s tun_s_e0 e0_c0"/>
    <route id="bg_83" edges="a3_b3 b3_rW rW_rS rS_c2 c2_c1"/>
    <route id="bg_84" edges="w6_a6 a6_a5 a5_five five_old4"/>
    <route id="bg_85" edges="rW_rS rS_c2 c2_d2 d2_d3 d3_e3"/>
    <route id="bg_86" edges="c4_d4 d4_d5 d5_e5 e5_e4"/>
    <route id="bg_87" edges="five_c5 c5_c4 c4_rN rN_rNW rNW_old4"/>
    <route id="bg_88" edges="a3_w3 w3_w2 w2_w1 w1_b0"/>
    <route id="bg_89" edges="b1_b0 b0_w1"/>
    <route id="bg_90" edges="b3_rW rW_rS rS_c2 c2_d2 d2_e2"/>
    <route id="bg_91" edges="b4_b3 b3_b2 b2_b1 b1_c1"/>
    <route id="bg_92" edges="d2_d3 d3_d4 d4_c4 c4_c5"/>
    <route id="bg_93" edges="f2_e2 e2_d2 d2_c2 c2_c1"/>
    <route id="bg_94" edges="c4_c5 c5_d5 d5_d6 d6_f6"/>
    <route id="bg_95" edges="e3_e4 e4_d4 d4_d3 d3_d2"/>
    <route id="bg_96" edges="d3_d2 d2_c2 c2_rS rS_rE rE_rN rN_rNW rNW_old4"/>
    <route id="bg_97" edges="c6_c5 c5_five five_b4"/>
    <route id="bg_98" edges="c1_c0 c0_b0 b0_b1"/>
    <route id="bg_99" edges="old4_b4 b4_a4 a4_a5 a5_w5"/>
    <route id="bg_100" edges="a3_a4 a4_b4 b4_old4 old4_rNW rNW_rW"/>
    <route id="bg_101" edges="a5_five five_c5 c5_d5"/>
    <route id="bg_102" edges="c6_d6 d6_f6 f6_f5"/>
    <route id="bg_103" edges="rS_rE rE_rN rN_c4 c4_d4 d4_e4 e4_e5"/>
    <route id="bg_104" edges="e3_e2 e2_f2 f2_f3 f3_e3"/>
    <route id="bg_105" edges="tun_s_tun_n tun_n_e2 e2_d2 d2_d1 d1_f1"/>
    <route id="bg_106" edges="a1_b1 b1_b0 b0_w1"/>
    <route id="bg_107" edges="c2_d2 d2_e2 e2_f2 f2_f1"/>
    <route id="bg_108" edges="w2_w3 w3_a3 a3_a4 a4_b4"/>
    <route id="bg_109" edges="a3_b3 b3_b4 b4_old4 old4_rNW rNW_rW"/>
    <route id="bg_110" edges="c2_d2 d2_e2 e2_tun_n tun_n_tun_s"/>
    <route id="bg_111" edges="c0_c1 c1_d1 d1_f1"/>
    <route id="bg_112" edges="b2_a2 a2_a1 a1_b1 b1_b2"/>
    <route id="bg_113" edges="c5_five five_b6 b6_c6"/>
    <route id="bg_114" edges="a2_a1 a1_w1 w1_b0"/>
    <route id="bg_115" edges="w5_w4 w4_w3 w3_a3 a3_a2"/>
    <route id="bg_116" edges="f4_f3 f3_f2 f2_f1 f1_d1"/>
    <route id="bg_117" edges="d5_d6 d6_c6 c6_c5 c5_d5"/>
    <route id="bg_118" edges="d3_d2 d2_d1 d1_c1 c1_b1"/>
    <route id="bg_119" edges="d4_d5 d5_e5 e5_e4 e4_f4"/>
    <route id="bg_120" edges="e4_d4 d4_c4 c4_rN rN_rNW rNW_rW rW_b3"/>
    <route id="bg_121" edges="f2_f3 f3_e3 e3_e4 e4_d4"/>
    <route id="bg_122" edges="a2_w2 w2_w1 w1_b0"/>
    <route id="bg_123" edges="rW_rS rS_rE rE_rN rN_c4 c4_d4 d4_d3"/>
    <route id="bg_124" edges="f2_f1 f1_f0 f0_e0 e0_tun_s"/>
    <route id="bg_125" edges="a2_a3 a3_w3 w3_w2 w2_a2"/>
    <route id="bg_126" edges="f1_d1 d1_c1 c1_b1"/>
    <route id="bg_127" edges="w3_w4 w4_w5 w5_a5 a5_a6"/>
    <route id="bg_128" edges="a5_a6 a6_w6 w6_w5 w5_a5"/>
    <route id="bg_129" edges="e2_d2 d2_d3 d3_e3 e3_e4 e4_f4"/>
    <route id="bg_130" edges="w4_w3 w3_w2 w2_w1 w1_a1"/>
    <route id="bg_131" edges="e3_e2 e2_f2 f2_f3 f3_e3"/>
    <route id="bg_132" edges="f4_f3 f3_e3 e3_e4 e4_d4"/>
    <route id="bg_133" edges="b0_w1 w1_w2"/>
    <route id="bg_134" edges="c2_c1 c1_c0 c0_b0"/>
    <route id="bg_135" edges="c1_b1 b1_b0 b0_w1"/>
    <route id="bg_136" edges="d1_f1 f1_f0 f0_e0"/>
    <route id="bg_137" edges="b0_w1 w1_a1"/>
    <route id="bg_138" edges="b4_old4 old4_rNW rNW_rW rW_b3 b3_a3"/>
    <route id="bg_139" edges="e5_d5 d5_d4 d4_e4 e4_e5 e5_f5"/>
    <route id="bg_140" edges="a1_b1 b1_c1 c1_c0"/>
    <route id="bg_141" edges="b2_a2 a2_a1 a1_b1 b1_b0"/>
    <route id="bg_142" edges="b3_b4 b4_five five_c5 c5_c6"/>
    <route id="bg_143" edges="a5_w5 w5_w6 w6_a6 a6_a5"/>
    <route id="bg_144" edges="a3_b3 b3_b2 b2_a2 a2_w2"/>
    <route id="bg_145" edges="c5_d5 d5_e5 e5_f5 f5_f4"/>
    <route id="bg_146" edges="b3_b4 b4_five five_a5 a5_w5"/>
    <route id="bg_147" edges="e4_d4 d4_d5 d5_e5 e5_f5 f5_f6"/>
    <route id="bg_148" edges="b6_c6 c6_d6 d6_f6"/>
    <route id="bg_149" edges="w1_b0 b0_b1"/>
    <route id="bg_150" edges="e0_c0 c0_b0"/>
    <route id="bg_151" edges="rNW_rW rW_rS rS_c2 c2_b2 b2_b3"/>
    <route id="bg_152" edges="b3_rW rW_rS rS_rE rE_rN rN_c4 c4_c5"/>
    <route id="bg_153" edges="c5_c4 c4_old4 old4_rNW rNW_rW rW_b3"/>
    <route id="bg_154" edges="c5_d5 d5_d6 d6_f6"/>
    <route id="bg_155" edges="f3_f2 f2_f1 f1_d1"/>
    <route id="bg_156" edges="f0_e0 e0_tun_s tun_s_tun_n tun_n_e2 e2_e3"/>
    <route id="bg_157" edges="a2_a3 a3_b3 b3_b2 b2_a2"/>
    <route id="bg_158" edges="a6_a5 a5_five five_b4 b4_b3"/>
    <route id="bg_159" edges="rE_rN rN_c4 c4_d4 d4_d3 d3_e3"/>
    <route id="bg_160" edges="f5_e5 e5_d5 d5_d4 d4_c4"/>
    <route id="bg_161" edges="c6_d6 d6_d5 d5_d4 d4_e4"/>
    <route id="bg_162" edges="rS_c2 c2_d2 d2_e2 e2_tun_n tun_n_tun_s"/>
    <route id="bg_163" edges="w2_a2 a2_b2 b2_c2"/>
    <route id="bg_164" edges="c5_c6 c6_b6 b6_a6"/>
    <route id="bg_165" edges="old4_b4 b4_a4 a4_a3 a3_b3 b3_b2"/>
    <route id="bg_166" edges="c5_five five_a5 a5_w5 w5_w6"/>
    <route id="bg_167" edges="d5_c5 c5_c6 c6_d6 d6_f6"/>
    <route id="bg_168" edges="c2_c1 c1_d1 d1_f1"/>
    <route id="bg_169" edges="d2_d3 d3_d4 d4_d5 d5_e5"/>
    <route id="bg_170" edges="f3_f2 f2_f1 f1_f0 f0_e0"/>
    <route id="bg_171" edges="d2_d1 d1_c1 c1_b1"/>
    <route id="bg_172" edges="f4_f3 f3_f2 f2_e2 e2_e3"/>
    <route id="bg_173" edges="d1_d2 d2_d3 d3_e3 e3_f3"/>
    <route id="bg_174" edges="tun_s_tun_n tun_n_e2 e2_d2 d2_c2"/>
    <route id="bg_175" edges="b4_five five_old4 old4_rNW rNW_rW rW_b3"/>
    <route id="bg_176" edges="b4_b3 b3_a3 a3_w3 w3_w2"/>
    <route id="bg_177" edges="d5_e5 e5_f5 f5_f6 f6_d6"/>
    <route id="bg_178" edges="b3_rW rW_rS rS_rE rE_rN rN_c4 c4_d4"/>
    <route id="bg_179" edges="f1_f2 f2_e2 e2_e3 e3_f3"/>
    <route id="bg_180" edges="f3_e3 e3_e4 e4_f4 f4_f5"/>
    <route id="bg_181" edges="b0_w1 w1_w2"/>
    <route id="bg_182" edges="a6_b6 b6_five five_c5"/>
    <route id="bg_183" edges="a5_five five_b6 b6_c6"/>
    <route id="bg_184" edges="a4_a3 a3_a2 a2_b2 b2_b3"/>
    <route id="bg_185" edges="w5_w4 w4_w3 w3_w2 w2_w1"/>
    <route id="bg_186" edges="d1_d2 d2_e2 e2_tun_n tun_n_tun_s tun_s_e0"/>
    <route id="bg_187" edges="rE_rN rN_c4 c4_d4 d4_d3 d3_e3"/>
    <route id="bg_188" edges="c0_c1 c1_d1 d1_d2 d2_e2"/>
    <route id="bg_189" edges="b1_b0 b0_c0 c0_c1"/>
    <route id="bg_190" edges="e5_d5 d5_c5 c5_c4 c4_d4"/>
    <route id="bg_191" edges="c6_c5 c5_five five_a5"/>
    <route id="bg_192" edges="b4_b3 b3_rW rW_rS rS_rE rE_d3"/>
    <route id="bg_193" edges="f3_e3 e3_d3 d3_d2 d2_d1"/>
    <route id="bg_194" edges="d4_d5 d5_d6 d6_c6 c6_b6"/>
    <route id="bg_195" edges="rN_rNW rNW_old4 old4_c4 c4_c5 c5_five"/>
    <route id="bg_196" edges="d3_d4 d4_e4 e4_e5 e5_d5 d5_d6"/>
    <route id="bg_197" edges="a4_b4 b4_five five_old4 old4_b4"/>
    <route id="bg_198" edges="rN_c4 c4_c5 c5_c6 c6_b6"/>
    <route id="bg_199" edges="e4_e3 e3_e2 e2_d2 d2_d3"/>
    <route id="bg_200" edges="d5_e5 e5_f5 f5_f4"/>
    <route id="bg_201" edges="a5_a6 a6_b6 b6_five five_old4"/>
    <route id="bg_202" edges="e0_tun_s tun_s_tun_n tun_n_e2 e2_d2 d2_d1"/>
    <route id="bg_203" edges="a6_b6 b6_c6 c6_c5"/>
    <route id="bg_204" edges="e3_f3 f3_f2 f2_f1 f1_f0"/>
    <route id="bg_205" edges="b2_c2 c2_rS rS_rE rE_rN rN_rNW rNW_old4"/>
    <route id="bg_206" edges="e0_tun_s tun_s_tun_n tun_n_e2 e2_d2 d2_d1"/>
    <route id="bg_207" edges="a2_a1 a1_w1 w1_w2 w2_w3"/>
    <route id="bg_208" edges="c1_b1 b1_b0 b0_c0"/>
    <route id="bg_209" edges="w2_w1 w1_b0"/>
    <route id="bg_210" edges="old4_b4 b4_five five_b6 b6_a6"/>
    <route id="bg_211" edges="w2_w1 w1_b0"/>
    <route id="bg_212" edges="b1_b2 b2_a2 a2_a3 a3_b3"/>
    <route id="bg_213" edges="f4_f5 f5_f6"/>
    <route id="bg_214" edges="c2_c1 c1_b1 b1_b2"/>
    <route id="bg_215" edges="e3_f3 f3_f4 f4_e4 e4_d4"/>
    <route id="bg_216" edges="f1_f2 f2_e2 e2_d2 d2_d1"/>
    <route id="bg_217" edges="b4_b3 b3_a3 a3_w3 w3_w2"/>
    <route id="bg_218" edges="e2_tun_n tun_n_tun_s tun_s_e0 e0_c0"/>
    <route id="bg_219" edges="w3_w2 w2_w1 w1_b0"/>
    <route id="bg_220" edges="e4_e3 e3_f3 f3_f2 f2_e2"/>
    <route id="bg_221" edges="w1_a1 a1_b1 b1_c1"/>
    <route id="bg_222" edges="w1_a1 a1_b1 b1_b2 b2_c2"/>
    <route id="bg_223" edges="a2_b2 b2_b3 b3_rW rW_rS rS_rE"/>
    <route id="bg_224" edges="e4_e3 e3_e2 e2_tun_n tun_n_tun_s tun_s_e0"/>
    <route id="bg_225" edges="d6_f6 f6_f5 f5_e5"/>
    <route id="bg_226" edges="w1_b0 b0_c0"/>
    <route id="bg_227" edges="c6_b6 b6_a6 a6_w6"/>
    <route id="bg_228" edges="b4_old4 old4_c4 c4_rN rN_rNW rNW_old4 old4_b4"/>
    <route id="bg_229" edges="e5_f5 f5_f4 f4_f3"/>
    <route id="bg_230" edges="a3_w3 w3_w2 w2_a2 a2_a3"/>
    <route id="bg_231" edges="f2_f3 f3_e3 e3_e2 e2_tun_n tun_n_tun_s"/>
    <route id="bg_232" edges="e4_e5 e5_d5 d5_c5 c5_c6"/>
    <route id="bg_233" edges="d1_c1 c1_c2 c2_rS rS_rE rE_d3"/>
    <route id="bg_234" edges="w3_a3 a3_b3 b3_b4 b4_five"/>
    <route id="bg_235" edges="f6_f5 f5_e5 e5_e4 e4_f4"/>
    <route id="bg_236" edges="d3_rE rE_rN rN_c4 c4_old4 old4_b4 b4_a4"/>
    <route id="bg_237" edges="tun_s_e0 e0_c0 c0_c1"/>
    <route id="bg_238" edges="d2_c2 c2_c1 c1_b1"/>
    <route id="bg_239" edges="e5_e4 e4_f4 f4_f5"/>
    <route id="bg_240" edges="a3_w3 w3_w4 w4_a4 a4_a5"/>
    <route id="bg_241" edges="b0_c0 c0_e0"/>
    <route id="bg_242" edges="rE_rN rN_c4 c4_c5 c5_c6 c6_b6"/>
    <route id="bg_243" edges="c5_five five_b4 b4_b3 b3_b2"/>
    <route id="bg_244" edges="b6_five five_old4 old4_rNW rNW_rW rW_b3"/>
    <route id="bg_245" edges="f3_f2 f2_e2 e2_e3 e3_d3"/>
    <route id="bg_246" edges="f1_f0 f0_e0 e0_tun_s tun_s_tun_n"/>
    <route id="bg_247" edges="a4_b4 b4_old4 old4_five five_a5"/>
    <route id="bg_248" edges="e2_f2 f2_f1 f1_d1"/>
    <route id="bg_249" edges="old4_rNW rNW_rW rW_rS rS_rE rE_d3 d3_d4 d4_e4"/>
    <route id="bg_250" edges="e3_d3 d3_rE rE_rN rN_c4 c4_d4"/>
    <route id="bg_251" edges="b2_b1 b1_c1 c1_d1"/>
    <route id="bg_252" edges="b1_b2 b2_c2 c2_c1"/>
    <route id="bg_253" edges="b4_b3 b3_b2 b2_b1 b1_b0"/>
    <route id="bg_254" edges="f2_f1 f1_f0 f0_e0 e0_tun_s"/>
    <route id="bg_255" edges="d6_d5 d5_c5 c5_five"/>
    <route id="bg_256" edges="w1_a1 a1_a2 a2_b2 b2_c2"/>
    <route id="bg_257" edges="d2_e2 e2_tun_n tun_n_tun_s tun_s_e0 e0_f0"/>
    <route id="bg_258" edges="c2_rS rS_rE rE_rN rN_c4 c4_old4 old4_rNW rNW_rW"/>
    <route id="bg_259" edges="c5_c6 c6_d6 d6_d5 d5_d4"/>
    <route id="bg_260" edges="five_b4 b4_b3 b3_a3 a3_w3"/>
    <route id="bg_261" edges="f6_d6 d6_c6 c6_b6"/>
    <route id="bg_262" edges="w5_a5 a5_a4 a4_w4 w4_w3"/>
    <route id="bg_263" edges="a5_a4 a4_b4 b4_old4 old4_c4 c4_rN"/>
    <route id="bg_264" edges="f2_e2 e2_d2 d2_d1 d1_f1"/>
    <route id="bg_265" edges="b2_b3 b3_rW rW_rS rS_rE rE_d3"/>
    <route id="bg_266" edges="c1_d1 d1_d2 d2_e2 e2_e3"/>
    <route id="bg_267" edges="f3_f2 f2_f1 f1_f0 f0_e0"/>
    <route id="bg_268" edges="f3_e3 e3_e2 e2_d2 d2_c2"/>
    <route id="bg_269" edges="w3_w4 w4_a4 a4_a3 a3_a2"/>
    <route id="bg_270" edges="a2_b2 b2_c2 c2_d2"/>
    <route id="bg_271" edges="w6_w5 w5_w4 w4_w3 w3_w2"/>
    <route id="bg_272" edges="b3_b2 b2_b1 b1_c1 c1_c0"/>
    <route id="bg_273" edges="rS_rE rE_rN rN_c4 c4_old4 old4_five five_c5"/>
    <route id="bg_274" edges="e3_e2 e2_tun_n tun_n_tun_s tun_s_e0 e0_c0"/>
    <route id="bg_275" edges="b4_old4 old4_rNW rNW_rW rW_rS rS_c2 c2_c1"/>
    <route id="bg_276" edges="d6_c6 c6_b6 b6_a6"/>
    <route id="bg_277" edges="d2_e2 e2_tun_n tun_n_tun_s tun_s_e0 e0_c0"/>
    <route id="bg_278" edges="e5_d5 d5_d6 d6_f6"/>
    <route id="bg_279" edges="f0_e0 e0_tun_s tun_s_tun_n tun_n_e2 e2_e3"/>
    <route id="bg_280" edges="d2_c2 c2_b2 b2_a2"/>
    <route id="bg_281" edges="b6_c6 c6_c5 c5_c4"/>
    <route id="bg_282" edges="f1_d1 d1_c1 c1_b1"/>
    <route id="bg_283" edges="d2_e2 e2_tun_n tun_n_tun_s tun_s_e0 e0_c0"/>
    <route id="bg_284" edges="b3_b4 b4_old4 old4_rNW rNW_rW rW_rS rS_rE rE_rN"/>
    <route id="bg_285" edges="e5_f5 f5_f4 f4_e4"/>
    <route id="bg_286" edges="f6_f5 f5_f4"/>
    <route id="bg_287" edges="f6_f5 f5_f4"/>
    <route id="bg_288" edges="c6_c5 c5_c4 c4_old4 old4_rNW"/>
    <route id="bg_289" edges="old4_rNW rNW_rW rW_rS rS_rE rE_d3 d3_e3 e3_e2"/>
    <route id="bg_290" edges="e0_c0 c0_b0"/>
    <route id="bg_291" edges="d5_d6 d6_c6 c6_c5 c5_d5"/>
    <route id="bg_292" edges="d1_c1 c1_b1 b1_b0"/>
    <route id="bg_293" edges="f2_f3 f3_e3 e3_d3 d3_d2"/>
    <route id="bg_294" edges="e0_c0 c0_c1 c1_c2"/>
    <route id="bg_295" edges="a3_w3 w3_w2 w2_a2 a2_a3"/>
    <route id="bg_296" edges="b0_w1 w1_a1"/>
    <route id="bg_297" edges="e3_e2 e2_d2 d2_d1 d1_f1"/>
    <route id="bg_298" edges="w5_w6 w6_a6 a6_a5 a5_w5"/>
    <route id="bg_299" edges="d6_d5 d5_c5 c5_c4 c4_d4"/>
    <route id="ego_random_0" edges="d1_d2 d2_c2"/>
    <route id="ego_random_1" edges="rS_rE rE_d3 d3_d4"/>
    <route id="ego_random_2" edges="e5_e4 e4_f4"/>
    <route id="ego_random_3" edges="b2_b3 b3_b4"/>
    <route id="ego_random_4" edges="d3_d4 d4_c4"/>
    <route id="ego_random_5" edges="d5_d6 d6_c6"/>
    <route id="ego_random_6" edges="e2_f2 f2_f3"/>
    <route id="ego_random_7" edges="d3_d2 d2_e2"/>
    <route id="ego_random_8" edges="a5_a4 a4_b4"/>
    <route id="ego_random_9" edges="b1_b2 b2_a2"/>
    <route id="ego_random_10" edges="e2_d2 d2_d3"/>
    <route id="ego_random_11" edges="b1_b2 b2_b3"/>
    <route id="ego_random_12" edges="b4_b3 b3_b2"/>
    <route id="ego_random_13" edges="w5_w6 w6_a6"/>
    <route id="ego_random_14" edges="a5_a6 a6_w6"/>
    <route id="ego_random_15" edges="b3_b4 b4_a4"/>
    <route id="ego_random_16" edges="five_old4 old4_rNW"/>
    <route id="ego_random_17" edges="c2_c1 c1_c0"/>
    <route id="ego_random_18" edges="c4_c5 c5_c6"/>
    <route id="ego_random_19" edges="e0_f0 f0_f1"/>
    <route id="ego_random_20" edges="rS_c2 c2_d2"/>
    <route id="ego_random_21" edges="b1_b2 b2_b3"/>
    <route id="ego_random_22" edges="e4_e3 e3_e2"/>
    <route id="ego_random_23" edges="a4_a3 a3_w3"/>
    <route id="ego_random_24" edges="f3_e3 e3_d3"/>
    <route id="ego_random_25" edges="c2_rS rS_rE rE_rN rN_rNW rNW_rW"/>
    <route id="ego_random_26" edges="b3_b4 b4_five"/>
    <route id="ego_random_27" edges="a1_a2 a2_a3"/>
    <route id="ego_random_28" edges="a6_b6 b6_five"/>
    <route id="ego_random_29" edges="w4_w5 w5_w6"/>
    <route id="ego_random_30" edges="c2_d2 d2_e2"/>
    <route id="ego_random_31" edges="a2_a1 a1_w1"/>
    <route id="ego_random_32" edges="a4_a3 a3_b3"/>
    <route id="ego_random_33" edges="c2_rS rS_rE rE_rN rN_rNW rNW_rW"/>
    <route id="ego_random_34" edges="a2_a1 a1_b1"/>
    <route id="ego_random_35" edges="f3_f4 f4_e4"/>
    <route id="ego_random_36" edges="e3_e2 e2_tun_n"/>
    <route id="ego_random_37" edges="five_old4 old4_rNW"/>
    <route id="ego_random_38" edges="f1_f0 f0_e0"/>
    <route id="ego_random_39" edges="c4_rN rN_rNW rNW_old4"/>
    <route id="ego_random_40" edges="a3_b3 b3_b2"/>
    <route id="ego_random_41" edges="f4_f3 f3_f2"/>
    <route id="ego_random_42" edges="rN_c4 c4_c5"/>
    <route id="ego_random_43" edges="a6_b6 b6_five"/>
    <route id="ego_random_44" edges="old4_b4 b4_b3"/>
    <route id="ego_random_45" edges="w4_w5 w5_a5"/>
    <route id="ego_random_46" edges="a4_a5 a5_a6"/>
    <route id="ego_random_47" edges="b3_a3 a3_a2"/>
    <route id="ego_random_48" edges="a6_b6 b6_five"/>
    <route id="ego_random_49" edges="five_old4 old4_b4"/>
    <route id="ego_random_50" edges="d4_e4 e4_e3"/>
    <route id="ego_random_51" edges="rW_b3 b3_a3"/>
    <route id="ego_random_52" edges="w3_a3 a3_a4"/>
    <route id="ego_random_53" edges="d4_c4 c4_rN"/>
    <route id="ego_random_54" edges="d5_c5 c5_c4"/>
    <route id="ego_random_55" edges="a3_w3 w3_w2"/>
    <route id="ego_random_56" edges="b4_old4 old4_rNW"/>
    <route id="ego_random_57" edges="rE_rN rN_c4 c4_d4"/>
    <route id="ego_random_58" edges="a4_a3 a3_b3"/>
    <route id="ego_random_59" edges="rNW_rW rW_rS rS_rE rE_rN rN_c4"/>
    <route id="ego_random_60" edges="w3_w2 w2_w1"/>
    <route id="ego_random_61" edges="w2_a2 a2_a1"/>
    <route id="ego_random_62" edges="f2_e2 e2_tun_n"/>
    <route id="ego_random_63" edges="d4_d3 d3_d2"/>
    <route id="ego_random_64" edges="b2_a2 a2_a1"/>
    <route id="ego_random_65" edges="e3_d3 d3_rE"/>
    <route id="ego_random_66" edges="b1_b2 b2_b3"/>
    <route id="ego_random_67" edges="b4_b3 b3_b2"/>
    <route id="ego_random_68" edges="a3_w3 w3_w2"/>
    <route id="ego_random_69" edges="d5_d4 d4_c4"/>
    <route id="ego_random_70" edges="b4_old4 old4_c4"/>
    <route id="ego_random_71" edges="f1_f0 f0_e0"/>
    <route id="ego_random_72" edges="d4_c4 c4_old4"/>
    <route id="ego_random_73" edges="rN_rNW rNW_old4 old4_b4"/>
    <route id="ego_random_74" edges="w1_a1 a1_a2"/>
    <route id="ego_random_75" edges="w6_w5 w5_w4"/>
    <route id="ego_random_76" edges="c4_d4 d4_d5"/>
    <route id="ego_random_77" edges="a2_a1 a1_b1"/>
    <route id="ego_random_78" edges="a3_a2 a2_a1"/>
    <route id="ego_random_79" edges="a1_b1 b1_b2"/>
    <route id="ego_random_80" edges="e3_f3 f3_f2"/>
    <route id="ego_random_81" edges="d6_d5 d5_d4"/>
    <route id="ego_random_82" edges="w2_w3 w3_a3"/>
    <route id="ego_random_83" edges="w2_a2 a2_a3"/>
    <route id="ego_random_84" edges="a3_a4 a4_b4"/>
    <route id="ego_random_85" edges="b4_old4 old4_rNW"/>
    <route id="ego_random_86" edges="d2_c2 c2_c1"/>
    <route id="ego_random_87" edges="f4_e4 e4_e3"/>
    <route id="ego_random_88" edges="c6_c5 c5_c4"/>
    <route id="ego_random_89" edges="d2_d3 d3_rE"/>
    <route id="ego_random_90" edges="w5_w6 w6_a6"/>
    <route id="ego_random_91" edges="e5_e4 e4_f4"/>
    <route id="ego_random_92" edges="rE_d3 d3_d4"/>
    <route id="ego_random_93" edges="b6_a6 a6_w6"/>
    <route id="ego_random_94" edges="d5_e5 e5_f5"/>
    <route id="ego_random_95" edges="w2_w3 w3_w4"/>
    <route id="ego_random_96" edges="w5_w6 w6_a6"/>
    <route id="ego_random_97" edges="rS_c2 c2_c1"/>
    <route id="ego_random_98" edges="a3_b3 b3_b4"/>
    <route id="ego_random_99" edges="e4_e5 e5_f5"/>
    <route id="ego_roundabout_0" edges="c4_rN rN_rNW rNW_old4"/>
    <route id="ego_roundabout_1" edges="d3_rE rE_rN rN_rNW rNW_old4"/>
    <route id="ego_roundabout_2" edges="b3_rW rW_rS rS_c2"/>
    <route id="ego_roundabout_3" edges="d3_rE rE_rN rN_rNW rNW_old4"/>
    <route id="ego_roundabout_4" edges="d3_rE rE_rN rN_rNW rNW_old4"/>
    <route id="ego_roundabout_5" edges="d3_rE rE_rN rN_c4"/>
    <route id="ego_roundabout_6" edges="c2_rS rS_rE rE_d3"/>
    <route id="ego_roundabout_7" edges="b3_rW rW_rS rS_c2"/>
    <route id="ego_roundabout_8" edges="d3_rE rE_rN rN_c4"/>
    <route id="ego_roundabout_9" edges="d3_rE rE_rN rN_c4"/>
    <route id="ego_roundabout_10" edges="d3_rE rE_rN rN_c4"/>
    <route id="ego_roundabout_11" edges="c2_rS rS_rE rE_rN rN_c4"/>
    <route id="ego_roundabout_12" edges="b3_rW rW_rS rS_c2"/>
    <route id="ego_roundabout_13" edges="c2_rS rS_rE rE_d3"/>
    <route id="ego_roundabout_14" edges="c4_rN rN_rNW rNW_old4"/>
    <route id="ego_roundabout_15" edges="b3_rW rW_rS rS_c2"/>
    <route id="ego_roundabout_16" edges="c4_rN rN_rNW rNW_old4"/>
    <route id="ego_roundabout_17" edges="c4_rN rN_rNW rNW_old4"/>
    <route id="ego_roundabout_18" edges="b3_rW rW_rS rS_c2"/>
    <route id="ego_roundabout_19" edges="d3_rE rE_rN rN_c4"/>
    <route id="ego_roundabout_20" edges="b3_rW rW_rS rS_c2"/>
    <route id="ego_roundabout_21" edges="b3_rW rW_rS rS_c2"/>
    <route id="ego_roundabout_22" edges="c4_rN rN_rNW rNW_rW rW_rS rS_c2"/>
    <route id="ego_roundabout_23" edges="d3_rE rE_rN rN_c4"/>
    <route id="ego_roundabout_24" edges="d3_rE rE_rN rN_c4"/>
    <route id="ego_roundabout_25" edges="c4_rN rN_rNW rNW_old4"/>
    <route id="ego_roundabout_26" edges="c2_rS rS_rE rE_rN rN_c4"/>
    <route id="ego_roundabout_27" edges="c2_rS rS_rE rE_rN rN_c4"/>
    <route id="ego_roundabout_28" edges="c4_rN rN_rNW rNW_old4"/>
    <route id="ego_roundabout_29" edges="c4_rN rN_rNW rNW_old4"/>
    <route id="ego_roundabout_30" edges="b3_rW rW_rS rS_c2"/>
    <route id="ego_roundabout_31" edges="c2_rS rS_rE rE_d3"/>
    <route id="ego_roundabout_32" edges="d3_rE rE_rN rN_rNW rNW_old4"/>
    <route id="ego_roundabout_33" edges="c2_rS rS_rE rE_rN rN_c4"/>
    <route id="ego_roundabout_34" edges="b3_rW rW_rS rS_c2"/>
    <route id="ego_roundabout_35" edges="c2_rS rS_rE rE_d3"/>
    <route id="ego_roundabout_36" edges="c2_rS rS_rE rE_d3"/>
    <route id="ego_roundabout_37" edges="c2_rS rS_rE rE_d3"/>
    <route id="ego_roundabout_38" edges="c2_rS rS_rE rE_d3"/>
    <route id="ego_roundabout_39" edges="old4_rNW rNW_rW rW_rS rS_c2"/>
    <route id="ego_roundabout_40" edges="c2_rS rS_rE rE_d3"/>
    <route id="ego_roundabout_41" edges="d3_rE rE_rN rN_c4"/>
    <route id="ego_roundabout_42" edges="c2_rS rS_rE rE_d3"/>
    <route id="ego_roundabout_43" edges="c4_rN rN_rNW rNW_rW rW_b3"/>
    <route id="ego_roundabout_44" edges="c2_rS rS_rE rE_d3"/>
    <route id="ego_roundabout_45" edges="c4_rN rN_rNW rNW_old4"/>
    <route id="ego_roundabout_46" edges="d3_rE rE_rN rN_rNW rNW_old4"/>
    <route id="ego_roundabout_47" edges="c4_rN rN_rNW rNW_rW rW_b3"/>
    <route id="ego_roundabout_48" edges="d3_rE rE_rN rN_c4"/>
    <route id="ego_roundabout_49" edges="d3_rE rE_rN rN_c4"/>
    <route id="ego_roundabout_50" edges="d3_rE rE_rN rN_c4"/>
    <route id="ego_roundabout_51" edges="c4_rN rN_rNW rNW_old4"/>
    <route id="ego_roundabout_52" edges="c4_rN rN_rNW rNW_old4"/>
    <route id="ego_roundabout_53" edges="c4_rN rN_rNW rNW_old4"/>
    <route id="ego_roundabout_54" edges="b3_rW rW_rS rS_c2"/>
    <route id="ego_roundabout_55" edges="c4_rN rN_rNW rNW_old4"/>
    <route id="ego_roundabout_56" edges="b3_rW rW_rS rS_c2"/>
    <route id="ego_roundabout_57" edges="c4_rN rN_rNW rNW_rW rW_b3"/>
    <route id="ego_roundabout_58" edges="c4_rN rN_rNW rNW_old4"/>
    <route id="ego_roundabout_59" edges="c2_rS rS_rE rE_rN rN_c4"/>
    <route id="ego_roundabout_60" edges="c2_rS rS_rE rE_d3"/>
    <route id="ego_roundabout_61" edges="old4_rNW rNW_rW rW_rS rS_c2"/>
    <route id="ego_roundabout_62" edges="d3_rE rE_rN rN_c4"/>
    <route id="ego_roundabout_63" edges="c4_rN rN_rNW rNW_old4"/>
    <route id="ego_roundabout_64" edges="d3_rE rE_rN rN_c4"/>
    <route id="ego_roundabout_65" edges="c2_rS rS_rE rE_d3"/>
    <route id="ego_roundabout_66" edges="b3_rW rW_rS rS_c2"/>
    <route id="ego_roundabout_67" edges="c2_rS rS_rE rE_rN rN_c4"/>
    <route id="ego_roundabout_68" edges="c4_rN rN_rNW rNW_rW rW_rS rS_c2"/>
    <route id="ego_roundabout_69" edges="c2_rS rS_rE rE_d3"/>
    <route id="ego_roundabout_70" edges="b3_rW rW_rS rS_c2"/>
    <route id="ego_roundabout_71" edges="c2_rS rS_rE rE_rN rN_c4"/>
    <route id="ego_roundabout_72" edges="c2_rS rS_rE rE_d3"/>
    <route id="ego_roundabout_73" edges="c2_rS rS_rE rE_d3"/>
    <route id="ego_roundabout_74" edges="d3_rE rE_rN rN_rNW rNW_old4"/>
    <route id="ego_roundabout_75" edges="d3_rE rE_rN rN_c4"/>
    <route id="ego_roundabout_76" edges="b3_rW rW_rS rS_c2"/>
    <route id="ego_roundabout_77" edges="d3_rE rE_rN rN_c4"/>
    <route id="ego_roundabout_78" edges="c2_rS rS_rE rE_d3"/>
    <route id="ego_roundabout_79" edges="d3_rE rE_rN rN_rNW rNW_old4"/>
    <route id="ego_roundabout_80" edges="c4_rN rN_rNW rNW_rW rW_rS rS_c2"/>
    <route id="ego_roundabout_81" edges="d3_rE rE_rN rN_rNW rNW_old4"/>
    <route id="ego_roundabout_82" edges="b3_rW rW_rS rS_c2"/>
    <route id="ego_roundabout_83" edges="c2_rS rS_rE rE_d3"/>
    <route id="ego_roundabout_84" edges="c4_rN rN_rNW rNW_rW rW_b3"/>
    <route id="ego_roundabout_85" edges="b3_rW rW_rS rS_c2"/>
    <route id="ego_roundabout_86" edges="c2_rS rS_rE rE_rN rN_c4"/>
    <route id="ego_roundabout_87" edges="c2_rS rS_rE rE_d3"/>
    <route id="ego_roundabout_88" edges="c2_rS rS_rE rE_d3"/>
    <route id="ego_roundabout_89" edges="old4_rNW rNW_rW rW_rS rS_c2"/>
    <route id="ego_roundabout_90" edges="d3_rE rE_rN rN_c4"/>
    <route id="ego_roundabout_91" edges="old4_rNW rNW_rW rW_rS rS_c2"/>
    <route id="ego_roundabout_92" edges="c4_rN rN_rNW rNW_rW rW_rS rS_c2"/>
    <route id="ego_roundabout_93" edges="c4_rN rN_rNW rNW_old4"/>
    <route id="ego_roundabout_94" edges="c4_rN rN_rNW rNW_rW rW_b3"/>
    <route id="ego_roundabout_95" edges="c2_rS rS_rE rE_rN rN_c4"/>
    <route id="ego_roundabout_96" edges="b3_rW rW_rS rS_c2"/>
    <route id="ego_roundabout_97" edges="old4_rNW rNW_rW rW_rS rS_c2"/>
    <route id="ego_roundabout_98" edges="c4_rN rN_rNW rNW_old4"/>
    <route id="ego_roundabout_99" edges="c2_rS rS_rE rE_d3"/>
</routes>
