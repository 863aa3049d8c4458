<?xml version="1.0" encoding="UTF-8"?>
<!-- route pools for networks/town06/town06.net.xml, made by egads routes (seed 2026) -->
<routes>
    <route id="bg_0" edges="fn_m2_bn_4 bn_4_bn_3"/>
    <route id="bg_1" edges="hw_w_i1_e_dec i1_e_dec_i1_e_div i1_e_off"/>
    <route id="bg_2" edges="i2_e_off i2_ts_i2_fs i2_fs_fs_m2"/>
    <route id="bg_3" edges="i2_tn_i2_fn i2_fn_fn_m2"/>
    <route id="bg_4" edges="fs_w_i1_fs i1_fs_fs_m1"/>
    <route id="bg_5" edges="fn_m1_bn_2 bn_2_bn_3"/>
    <route id="bg_6" edges="bn_1_bn_0 bn_0_fn_w fn_w_i1_fn"/>
    <route id="bg_7" edges="i2_w_off i2_w_on i2_w_mrg_i2_w_acc"/>
    <route id="bg_8" edges="i1_fs_i1_ts i1_e_on i1_e_mrg_i1_e_acc"/>
    <route id="bg_9" edges="i1_e_off i1_ts_i1_fs i1_fs_bs_1"/>
    <route id="bg_10" edges="i1_e_div_i1_e_mrg i1_e_mrg_i1_e_acc"/>
    <route id="bg_11" edges="i3_fs_i3_ts i3_ts_i3_tn i3_tn_i3_fn"/>
    <route id="bg_12" edges="fs_m1_i1_fs i1_fs_bs_1"/>
    <route id="bg_13" edges="bn_4_fn_m2 fn_m2_i2_fn"/>
    <route id="bg_14" edges="i3_fn_fn_m2 fn_m2_bn_4"/>
    <route id="bg_15" edges="bn_3_i2_fn i2_fn_fn_m1"/>
    <route id="bg_16" edges="bn_4_bn_5 bn_5_i3_fn"/>
    <route id="bg_17" edges="bn_0_bn_1 bn_1_i1_fn i1_fn_i1_tn"/>
    <route id="bg_18" edges="i2_fs_bs_3 bs_3_bs_2"/>
    <route id="bg_19" edges="i1_fn_i1_tn i1_w_on i1_w_mrg_i1_w_acc i1_w_acc_hw_w"/>
    <route id="bg_20" edges="i3_fn_i3_tn i3_tn_i3_ts i3_ts_i3_fs"/>
    <route id="bg_21" edges="i1_fn_i1_tn i1_tn_i1_ts i1_ts_i1_fs"/>
    <route id="bg_22" edges="bs_3_i2_fs i2_fs_i2_ts i2_ts_i2_tn"/>
    <route id="bg_23" edges="i3_fs_fs_e fs_e_hw_e"/>
    <route id="bg_24" edges="bn_3_i2_fn i2_fn_fn_m1"/>
    <route id="bg_25" edges="i1_e_mrg_i1_e_acc i1_e_acc_i2_e_dec i2_e_dec_i2_e_div i2_e_div_i2_e_mrg"/>
    <route id="bg_26" edges="hw_e_fn_e fn_e_i3_fn"/>
    <route id="bg_27" edges="hw_e_i3_w_dec i3_w_dec_i3_w_div i3_w_div_i3_w_mrg"/>
    <route id="bg_28" edges="i3_e_div_i3_e_mrg i3_e_mrg_i3_e_acc"/>
    <route id="bg_29" edges="i1_e_dec_i1_e_div i1_e_div_i1_e_mrg"/>
    <route id="bg_30" edges="i2_w_div_i2_w_mrg i2_w_mrg_i2_w_acc"/>
    <route id="bg_31" edges="i3_e_mrg_i3_e_acc i3_e_acc_hw_e hw_e_fs_e"/>
    <route id="bg_32" edges="fs_e_hw_e hw_e_fn_e"/>
    <route id="bg_33" edges="i3_w_div_i3_w_mrg i3_w_mrg_i3_w_acc"/>
    <route id="bg_34" edges="i1_fn_i1_tn i1_w_on i1_w_mrg_i1_w_acc i1_w_acc_hw_w"/>
    <route id="bg_35" edges="fn_m2_bn_4 bn_4_bn_3"/>
    <route id="bg_36" edges="i2_e_dec_i2_e_div i2_e_div_i2_e_mrg"/>
    <route id="bg_37" edges="i3_fn_fn_m2 fn_m2_bn_4"/>
    <route id="bg_38" edges="fs_m2_i2_fs i2_fs_bs_3"/>
    <route id="bg_39" edges="i2_tn_i2_ts i2_ts_i2_fs i2_fs_bs_3"/>
    <route id="bg_40" edges="i1_fs_bs_1 bs_1_bs_0 bs_0_fs_w"/>
    <route id="bg_41" edges="i3_ts_i3_tn i3_tn_i3_fn i3_fn_fn_m2"/>
    <route id="bg_42" edges="bs_4_bs_5 bs_5_bs_6"/>
    <route id="bg_43" edges="i3_fs_bs_5 bs_5_bs_6 bs_6_fs_e"/>
    <route id="bg_44" edges="bs_2_fs_m1 fs_m1_i2_fs"/>
    <route id="bg_45" edges="i1_tn_i1_fn i1_fn_fn_w fn_w_bn_0"/>
    <route id="bg_46" edges="i1_w_dec_i1_w_div i1_w_off i1_tn_i1_ts"/>
    <route id="bg_47" edges="bn_6_fn_e fn_e_hw_e"/>
    <route id="bg_48" edges="i2_fs_fs_m2 fs_m2_bs_4"/>
    <route id="bg_49" edges="fn_m1_bn_2 bn_2_bn_1"/>
    <route id="bg_50" edges="bn_4_bn_3 bn_3_i2_fn"/>
    <route id="bg_51" edges="bn_3_bn_2 bn_2_bn_1"/>
    <route id="bg_52" edges="hw_e_i3_w_dec i3_w_dec_i3_w_div i3_w_off"/>
    <route id="bg_53" edges="hw_e_fn_e fn_e_bn_6"/>
    <route id="bg_54" edges="bn_3_i2_fn i2_fn_fn_m1"/>
    <route id="bg_55" edges="i3_e_mrg_i3_e_acc i3_e_acc_hw_e hw_e_fn_e"/>
    <route id="bg_56" edges="bs_1_bs_0 bs_0_fs_w fs_w_i1_fs"/>
    <route id="bg_57" edges="i3_w_dec_i3_w_div i3_w_div_i3_w_mrg"/>
    <route id="bg_58" edges="i3_fn_fn_m2 fn_m2_i2_fn"/>
    <route id="bg_59" edges="fs_m2_bs_4 bs_4_bs_3"/>
    <route id="bg_60" edges="bs_6_bs_5 bs_5_i3_fs i3_fs_fs_e"/>
    <route id="bg_61" edges="i1_w_off i1_tn_i1_ts"/>
    <route id="bg_62" edges="i3_w_acc_i2_w_dec i2_w_dec_i2_w_div i2_w_div_i2_w_mrg"/>
    <route id="bg_63" edges="fn_w_hw_w hw_w_fs_w"/>
    <route id="bg_64" edges="fs_e_bs_6 bs_6_bs_5 bs_5_bs_4"/>
    <route id="bg_65" edges="i2_tn_i2_ts i2_ts_i2_fs i2_fs_bs_3"/>
    <route id="bg_66" edges="fn_m1_i2_fn i2_fn_fn_m2"/>
    <route id="bg_67" edges="fs_e_hw_e hw_e_i3_w_dec"/>
    <route id="bg_68" edges="fn_m2_i2_fn i2_fn_fn_m1"/>
    <route id="bg_69" edges="i3_w_on i3_w_mrg_i3_w_acc i3_w_acc_i2_w_dec"/>
    <route id="bg_70" edges="i1_w_mrg_i1_w_acc i1_w_acc_hw_w hw_w_fs_w"/>
    <route id="bg_71" edges="i2_fn_fn_m2 fn_m2_i3_fn"/>
    <route id="bg_72" edges="i2_fn_bn_3 bn_3_bn_4"/>
    <route id="bg_73" edges="fn_m2_i3_fn i3_fn_fn_e"/>
    <route id="bg_74" edges="bs_6_fs_e fs_e_i3_fs i3_fs_i3_ts"/>
    <route id="bg_75" edges="bs_1_bs_0 bs_0_fs_w fs_w_i1_fs"/>
    <route id="bg_76" edges="i3_tn_i3_ts i3_ts_i3_fs i3_fs_bs_5"/>
    <route id="bg_77" edges="i2_tn_i2_ts i2_e_on"/>
    <route id="bg_78" edges="i3_fn_fn_m2 fn_m2_i2_fn"/>
    <route id="bg_79" edges="bs_4_bs_5 bs_5_bs_6"/>
    <route id="bg_80" edges="i2_w_off i2_tn_i2_fn i2_fn_bn_3"/>
    <route id="bg_81" edges="bn_2_fn_m1 fn_m1_i2_fn"/>
    <route id="bg_82" edges="fn_w_i1_fn i1_fn_fn_m1"/>
    <route id="bg_83" edges="i1_ts_i1_fs i1_fs_fs_m1"/>
    <route id="bg_84" edges="i2_e_on i2_e_mrg_i2_e_acc i2_e_acc_i3_e_dec"/>
    <route id="bg_85" edges="i3_tn_i3_ts i3_e_on"/>
    <route id="bg_86" edges="i2_fs_bs_3 bs_3_bs_4"/>
    <route id="bg_87" edges="bn_2_bn_1 bn_1_bn_0"/>
    <route id="bg_88" edges="i3_e_acc_hw_e hw_e_fs_e"/>
    <route id="bg_89" edges="hw_e_fs_e fs_e_bs_6"/>
    <route id="bg_90" edges="i2_ts_i2_tn i2_w_on"/>
    <route id="bg_91" edges="fs_e_bs_6 bs_6_bs_5 bs_5_bs_4"/>
    <route id="bg_92" edges="bs_2_bs_3 bs_3_bs_4"/>
    <route id="bg_93" edges="fn_w_bn_0 bn_0_bn_1 bn_1_bn_2"/>
    <route id="bg_94" edges="i1_fn_fn_w fn_w_hw_w"/>
    <route id="bg_95" edges="bn_2_fn_m1 fn_m1_i1_fn"/>
    <route id="bg_96" edges="i3_fn_fn_e fn_e_bn_6 bn_6_bn_5"/>
    <route id="bg_97" edges="i3_w_div_i3_w_mrg i3_w_mrg_i3_w_acc"/>
    <route id="bg_98" edges="bn_0_fn_w fn_w_hw_w"/>
    <route id="bg_99" edges="i2_tn_i2_ts i2_ts_i2_fs i2_fs_fs_m1"/>
    <route id="bg_100" edges="fs_e_hw_e hw_e_i3_w_dec"/>
    <route id="bg_101" edges="fs_m1_i1_fs i1_fs_bs_1"/>
    <route id="bg_102" edges="fs_m1_i1_fs i1_fs_bs_1"/>
    <route id="bg_103" edges="i3_e_acc_hw_e hw_e_fs_e"/>
    <route id="bg_104" edges="i1_fn_fn_m1 fn_m1_i2_fn"/>
    <route id="bg_105" edges="i2_ts_i2_tn i2_tn_i2_fn i2_fn_fn_m1"/>
    <route id="bg_106" edges="fn_e_hw_e hw_e_i3_w_dec"/>
    <route id="bg_107" edges="i1_e_on i1_e_mrg_i1_e_acc i1_e_acc_i2_e_dec"/>
    <route id="bg_108" edges="i3_e_dec_i3_e_div i3_e_div_i3_e_mrg"/>
    <route id="bg_109" edges="fs_w_i1_fs i1_fs_bs_1 bs_1_bs_0"/>
    <route id="bg_110" edges="i2_fs_fs_m2 fs_m2_bs_4"/>
    <route id="bg_111" edges="i3_e_off i3_ts_i3_fs i3_fs_fs_m2"/>
    <route id="bg_112" edges="i2_w_mrg_i2_w_acc i2_w_acc_i1_w_dec i1_w_dec_i1_w_div i1_w_div_i1_w_mrg"/>
    <route id="bg_113" edges="i3_w_off i3_w_on i3_w_mrg_i3_w_acc"/>
    <route id="bg_114" edges="i2_fn_fn_m1 fn_m1_bn_2"/>
    <route id="bg_115" edges="i1_e_off i1_ts_i1_tn"/>
    <route id="bg_116" edges="i3_w_mrg_i3_w_acc i3_w_acc_i2_w_dec i2_w_dec_i2_w_div i2_w_div_i2_w_mrg"/>
    <route id="bg_117" edges="i1_w_acc_hw_w hw_w_fs_w"/>
    <route id="bg_118" edges="bn_3_bn_4 bn_4_fn_m2"/>
    <route id="bg_119" edges="i1_fn_fn_w fn_w_bn_0 bn_0_bn_1"/>
    <route id="bg_120" edges="i1_fs_i1_ts i1_ts_i1_tn i1_w_on"/>
    <route id="bg_121" edges="bs_1_bs_2 bs_2_fs_m1"/>
    <route id="bg_122" edges="bn_4_fn_m2 fn_m2_i2_fn"/>
    <route id="bg_123" edges="i1_tn_i1_fn i1_fn_fn_m1"/>
    <route id="bg_124" edges="i1_e_off i1_ts_i1_fs i1_fs_bs_1"/>
    <route id="bg_125" edges="i1_ts_i1_tn i1_w_on"/>
    <route id="bg_126" edges="i1_w_mrg_i1_w_acc i1_w_acc_hw_w hw_w_fs_w"/>
    <route id="bg_127" edges="i3_fn_bn_5 bn_5_bn_6 bn_6_fn_e"/>
    <route id="bg_128" edges="i1_e_mrg_i1_e_acc i1_e_acc_i2_e_dec i2_e_dec_i2_e_div i2_e_off"/>
    <route id="bg_129" edges="bn_1_bn_2 bn_2_bn_3"/>
    <route id="bg_130" edges="i3_fn_bn_5 bn_5_bn_4"/>
    <route id="bg_131" edges="bn_1_i1_fn i1_fn_fn_m1"/>
    <route id="bg_132" edges="i1_tn_i1_fn i1_fn_fn_m1"/>
    <route id="bg_133" edges="i1_fs_i1_ts i1_ts_i1_tn i1_w_on"/>
    <route id="bg_134" edges="i3_w_off i3_w_on i3_w_mrg_i3_w_acc"/>
    <route id="bg_135" edges="i2_w_mrg_i2_w_acc i2_w_acc_i1_w_dec i1_w_dec_i1_w_div i1_w_div_i1_w_mrg"/>
    <route id="bg_136" edges="bn_5_bn_4 bn_4_bn_3"/>
    <route id="bg_137" edges="i1_fs_fs_w fs_w_bs_0 bs_0_bs_1"/>
    <route id="bg_138" edges="fs_m2_i3_fs i3_fs_bs_5"/>
    <route id="bg_139" edges="i1_fn_fn_m1 fn_m1_i2_fn"/>
    <route id="bg_140" edges="fn_m1_bn_2 bn_2_bn_3"/>
    <route id="bg_141" edges="i3_w_off i3_w_on i3_w_mrg_i3_w_acc"/>
    <route id="bg_142" edges="hw_w_fs_w fs_w_i1_fs"/>
    <route id="bg_143" edges="hw_e_fn_e fn_e_i3_fn"/>
    <route id="bg_144" edges="i2_w_div_i2_w_mrg i2_w_mrg_i2_w_acc"/>
    <route id="bg_145" edges="fn_w_bn_0 bn_0_bn_1 bn_1_i1_fn"/>
    <route id="bg_146" edges="fn_m2_i3_fn i3_fn_bn_5"/>
    <route id="bg_147" edges="bn_3_bn_2 bn_2_fn_m1"/>
    <route id="bg_148" edges="bs_2_bs_3 bs_3_bs_4"/>
    <route id="bg_149" edges="bn_3_bn_2 bn_2_fn_m1"/>
    <route id="bg_150" edges="fn_m2_bn_4 bn_4_bn_5"/>
    <route id="bg_151" edges="bs_1_bs_2 bs_2_bs_3"/>
    <route id="bg_152" edges="bs_4_bs_3 bs_3_i2_fs"/>
    <route id="bg_153" edges="bn_2_fn_m1 fn_m1_i2_fn"/>
    <route id="bg_154" edges="fs_e_hw_e hw_e_fn_e"/>
    <route id="bg_155" edges="fs_m2_bs_4 bs_4_bs_5"/>
    <route id="bg_156" edges="i3_fs_i3_ts i3_e_on i3_e_mrg_i3_e_acc"/>
    <route id="bg_157" edges="i3_fs_i3_ts i3_e_on i3_e_mrg_i3_e_acc"/>
    <route id="bg_158" edges="i1_ts_i1_fs i1_fs_bs_1 bs_1_bs_2"/>
    <route id="bg_159" edges="fn_m2_i3_fn i3_fn_i3_tn"/>
    <route id="bg_160" edges="i2_e_off i2_ts_i2_fs i2_fs_bs_3"/>
    <route id="bg_161" edges="i3_e_mrg_i3_e_acc i3_e_acc_hw_e hw_e_fn_e"/>
    <route id="bg_162" edges="hw_e_fn_e fn_e_bn_6"/>
    <route id="bg_163" edges="bs_0_bs_1 bs_1_i1_fs i1_fs_fs_w"/>
    <route id="bg_164" edges="i3_fs_i3_ts i3_e_on i3_e_mrg_i3_e_acc"/>
    <route id="bg_165" edges="bn_3_bn_2 bn_2_fn_m1"/>
    <route id="bg_166" edges="fn_m1_bn_2 bn_2_bn_3"/>
    <route id="bg_167" edges="fs_e_bs_6 bs_6_bs_5 bs_5_i3_fs"/>
    <route id="bg_168" edges="bn_3_i2_fn i2_fn_fn_m2"/>
    <route id="bg_169" edges="bn_2_fn_m1 fn_m1_i1_fn"/>
    <route id="bg_170" edges="i1_fs_i1_ts i1_e_on i1_e_mrg_i1_e_acc"/>
    <route id="bg_171" edges="bn_5_bn_6 bn_6_fn_e fn_e_i3_fn"/>
    <route id="bg_172" edges="fs_m1_i2_fs i2_fs_fs_m2"/>
    <route id="bg_173" edges="i1_e_div_i1_e_mrg i1_e_mrg_i1_e_acc"/>
    <route id="bg_174" edges="i1_fn_bn_1 bn_1_bn_2"/>
    <route id="bg_175" edges="fn_m1_bn_2 bn_2_bn_3"/>
    <route id="bg_176" edges="i2_w_on i2_w_mrg_i2_w_acc i2_w_acc_i1_w_dec"/>
    <route id="bg_177" edges="i3_fs_fs_m2 fs_m2_bs_4"/>
    <route id="bg_178" edges="i3_fn_i3_tn i3_w_on i3_w_mrg_i3_w_acc i3_w_acc_i2_w_dec"/>
    <route id="bg_179" edges="i2_w_div_i2_w_mrg i2_w_mrg_i2_w_acc"/>
    <route id="bg_180" edges="bs_1_bs_2 bs_2_bs_3"/>
    <route id="bg_181" edges="fn_m2_i2_fn i2_fn_fn_m1"/>
    <route id="bg_182" edges="fs_e_i3_fs i3_fs_i3_ts i3_ts_i3_tn"/>
    <route id="bg_183" edges="fn_m2_bn_4 bn_4_bn_3"/>
    <route id="bg_184" edges="bn_0_bn_1 bn_1_i1_fn i1_fn_fn_m1"/>
    <route id="bg_185" edges="bn_5_bn_6 bn_6_fn_e fn_e_i3_fn"/>
    <route id="bg_186" edges="fn_m2_i2_fn i2_fn_fn_m1"/>
    <route id="bg_187" edges="bn_6_fn_e fn_e_hw_e"/>
    <route id="bg_188" edges="fn_e_bn_6 bn_6_bn_5 bn_5_bn_4"/>
    <route id="bg_189" edges="bs_2_bs_3 bs_3_i2_fs"/>
    <route id="bg_190" edges="i3_e_div_i3_e_mrg i3_e_mrg_i3_e_acc"/>
    <route id="bg_191" edges="fs_e_i3_fs i3_fs_i3_ts i3_e_on"/>
    <route id="bg_192" edges="bn_1_bn_0 bn_0_fn_w fn_w_i1_fn"/>
    <route id="bg_193" edges="i3_w_mrg_i3_w_acc i3_w_acc_i2_w_dec i2_w_dec_i2_w_div i2_w_off"/>
    <route id="bg_194" edges="i2_fn_fn_m2 fn_m2_bn_4"/>
    <route id="bg_195" edges="i1_fs_i1_ts i1_e_on i1_e_mrg_i1_e_acc"/>
    <route id="bg_196" edges="i3_w_on i3_w_mrg_i3_w_acc i3_w_acc_i2_w_dec"/>
    <route id="bg_197" edges="hw_e_fn_e fn_e_i3_fn"/>
    <route id="bg_198" edges="fn_w_i1_fn i1_fn_fn_m1"/>
    <route id="bg_199" edges="hw_w_i1_e_dec i1_e_dec_i1_e_div i1_e_off"/>
    <route id="bg_200" edges="i3_e_div_i3_e_mrg i3_e_mrg_i3_e_acc"/>
    <route id="bg_201" edges="i1_w_div_i1_w_mrg i1_w_mrg_i1_w_acc"/>
    <route id="bg_202" edges="i1_fs_fs_m1 fs_m1_i2_fs"/>
    <route id="bg_203" edges="bn_0_bn_1 bn_1_bn_2"/>
    <route id="bg_204" edges="i2_ts_i2_tn i2_tn_i2_fn i2_fn_fn_m1"/>
    <route id="bg_205" edges="bn_2_bn_1 bn_1_i1_fn"/>
    <route id="bg_206" edges="bn_5_bn_4 bn_4_fn_m2"/>
    <route id="bg_207" edges="i2_w_off i2_tn_i2_ts"/>
    <route id="bg_208" edges="bs_6_bs_5 bs_5_i3_fs i3_fs_fs_e"/>
    <route id="bg_209" edges="i2_e_mrg_i2_e_acc i2_e_acc_i3_e_dec i3_e_dec_i3_e_div i3_e_off"/>
    <route id="bg_210" edges="bn_1_bn_2 bn_2_bn_3"/>
    <route id="bg_211" edges="i3_w_dec_i3_w_div i3_w_div_i3_w_mrg"/>
    <route id="bg_212" edges="i1_w_on i1_w_mrg_i1_w_acc i1_w_acc_hw_w"/>
    <route id="bg_213" edges="i3_ts_i3_tn i3_w_on"/>
    <route id="bg_214" edges="bn_6_fn_e fn_e_hw_e"/>
    <route id="bg_215" edges="bn_5_bn_4 bn_4_fn_m2"/>
    <route id="bg_216" edges="fn_m1_i1_fn i1_fn_i1_tn"/>
    <route id="bg_217" edges="i1_fn_i1_tn i1_w_on i1_w_mrg_i1_w_acc i1_w_acc_hw_w"/>
    <route id="bg_218" edges="bn_5_bn_4 bn_4_fn_m2"/>
    <route id="bg_219" edges="bs_5_bs_6 bs_6_fs_e fs_e_i3_fs"/>
    <route id="bg_220" edges="i1_fs_i1_ts i1_ts_i1_tn i1_w_on"/>
    <route id="bg_221" edges="i1_fs_fs_m1 fs_m1_i2_fs"/>
    <route id="bg_222" edges="bs_2_bs_1 bs_1_i1_fs"/>
    <route id="bg_223" edges="i3_fs_fs_m2 fs_m2_i2_fs"/>
    <route id="bg_224" edges="i2_fs_fs_m1 fs_m1_i1_fs"/>
    <route id="bg_225" edges="hw_e_i3_w_dec i3_w_dec_i3_w_div i3_w_off"/>
    <route id="bg_226" edges="i2_w_div_i2_w_mrg i2_w_mrg_i2_w_acc"/>
    <route id="bg_227" edges="fs_m2_i3_fs i3_fs_fs_e"/>
    <route id="bg_228" edges="bn_5_i3_fn i3_fn_fn_m2"/>
    <route id="bg_229" edges="fn_w_bn_0 bn_0_bn_1 bn_1_i1_fn"/>
    <route id="bg_230" edges="i3_tn_i3_ts i3_ts_i3_fs i3_fs_bs_5"/>
    <route id="bg_231" edges="i1_w_dec_i1_w_div i1_w_div_i1_w_mrg"/>
    <route id="bg_232" edges="i2_w_div_i2_w_mrg i2_w_mrg_i2_w_acc"/>
    <route id="bg_233" edges="bn_2_bn_3 bn_3_i2_fn"/>
    <route id="bg_234" edges="i1_ts_i1_fs i1_fs_fs_w fs_w_hw_w"/>
    <route id="bg_235" edges="i2_tn_i2_fn i2_fn_bn_3 bn_3_bn_4"/>
    <route id="bg_236" edges="bs_3_i2_fs i2_fs_i2_ts i2_e_on"/>
    <route id="bg_237" edges="i2_w_div_i2_w_mrg i2_w_mrg_i2_w_acc"/>
    <route id="bg_238" edges="bs_0_fs_w fs_w_i1_fs i1_fs_bs_1"/>
    <route id="bg_239" edges="bn_2_fn_m1 fn_m1_i1_fn"/>
    <route id="bg_240" edges="bn_5_bn_4 bn_4_bn_3"/>
    <route id="bg_241" edges="fs_e_i3_fs i3_fs_fs_m2"/>
    <route id="bg_242" edges="i2_e_dec_i2_e_div i2_e_off i2_ts_i2_fs"/>
    <route id="bg_243" edges="fs_e_i3_fs i3_fs_bs_5 bs_5_bs_4"/>
    <route id="bg_244" edges="i1_ts_i1_fs i1_fs_fs_w fs_w_hw_w"/>
    <route id="bg_245" edges="i3_e_mrg_i3_e_acc i3_e_acc_hw_e hw_e_fs_e"/>
    <route id="bg_246" edges="i1_w_off i1_w_on i1_w_mrg_i1_w_acc"/>
    <route id="bg_247" edges="i1_w_dec_i1_w_div i1_w_div_i1_w_mrg"/>
    <route id="bg_248" edges="i1_w_div_i1_w_mrg i1_w_mrg_i1_w_acc"/>
    <route id="bg_249" edges="i1_w_dec_i1_w_div i1_w_off i1_tn_i1_fn i1_fn_fn_m1"/>
    <route id="bg_250" edges="bs_4_bs_5 bs_5_i3_fs"/>
    <route id="bg_251" edges="i3_ts_i3_fs i3_fs_fs_e fs_e_bs_6"/>
    <route id="bg_252" edges="i1_e_off i1_e_on i1_e_mrg_i1_e_acc"/>
    <route id="bg_253" edges="i3_w_acc_i2_w_dec i2_w_dec_i2_w_div i2_w_off"/>
    <route id="bg_254" edges="fs_e_i3_fs i3_fs_bs_5 bs_5_bs_4"/>
    <route id="bg_255" edges="i2_fn_bn_3 bn_3_bn_2"/>
    <route id="bg_256" edges="bn_4_bn_5 bn_5_bn_6"/>
    <route id="bg_257" edges="fs_m2_i3_fs i3_fs_bs_5"/>
    <route id="bg_258" edges="i1_fn_fn_m1 fn_m1_i2_fn"/>
    <route id="bg_259" edges="bn_1_bn_2 bn_2_fn_m1"/>
    <route id="bg_260" edges="bs_4_bs_3 bs_3_i2_fs"/>
    <route id="bg_261" edges="bn_5_i3_fn i3_fn_fn_e fn_e_hw_e"/>
    <route id="bg_262" edges="hw_w_fn_w fn_w_bn_0"/>
    <route id="bg_263" edges="bn_4_bn_3 bn_3_bn_2"/>
    <route id="bg_264" edges="bs_4_bs_3 bs_3_bs_2"/>
    <route id="bg_265" edges="i2_fs_bs_3 bs_3_bs_2"/>
    <route id="bg_266" edges="i3_tn_i3_ts i3_ts_i3_fs i3_fs_bs_5"/>
    <route id="bg_267" edges="hw_e_fs_e fs_e_bs_6"/>
    <route id="bg_268" edges="i3_e_div_i3_e_mrg i3_e_mrg_i3_e_acc"/>
    <route id="bg_269" edges="i3_e_div_i3_e_mrg i3_e_mrg_i3_e_acc"/>
    <route id="bg_270" edges="bn_3_bn_4 bn_4_bn_5"/>
    <route id="bg_271" edges="i3_fs_fs_m2 fs_m2_i2_fs"/>
    <route id="bg_272" edges="i1_w_acc_hw_w hw_w_fn_w"/>
    <route id="bg_273" edges="i2_e_on i2_e_mrg_i2_e_acc i2_e_acc_i3_e_dec"/>
    <route id="bg_274" edges="fs_m1_bs_2 bs_2_bs_3"/>
    <route id="bg_275" edges="i3_fs_fs_m2 fs_m2_i2_fs"/>
    <route id="bg_276" edges="fs_m1_bs_2 bs_2_bs_1"/>
    <route id="bg_277" edges="i1_w_mrg_i1_w_acc i1_w_acc_hw_w hw_w_fn_w"/>
    <route id="bg_278" edges="fn_e_hw_e hw_e_i3_w_dec"/>
    <route id="bg_279" edges="i2_w_mrg_i2_w_acc i2_w_acc_i1_w_dec i1_w_dec_i1_w_div i1_w_off"/>
    <route id="bg_280" edges="fs_w_hw_w hw_w_fn_w"/>
    <route id="bg_281" edges="fn_w_hw_w hw_w_fs_w"/>
    <route id="bg_282" edges="i2_fn_bn_3 bn_3_bn_2"/>
    <route id="bg_283" edges="i3_w_dec_i3_w_div i3_w_off i3_w_on"/>
    <route id="bg_284" edges="bn_3_i2_fn i2_fn_i2_tn i2_tn_i2_ts"/>
    <route id="bg_285" edges="i2_ts_i2_fs i2_fs_fs_m1"/>
    <route id="bg_286" edges="fn_e_bn_6 bn_6_bn_5 bn_5_i3_fn"/>
    <route id="bg_287" edges="bn_6_fn_e fn_e_i3_fn i3_fn_i3_tn"/>
    <route id="bg_288" edges="i3_w_acc_i2_w_dec i2_w_dec_i2_w_div i2_w_div_i2_w_mrg"/>
    <route id="bg_289" edges="bs_5_bs_4 bs_4_fs_m2"/>
    <route id="bg_290" edges="i1_tn_i1_fn i1_fn_fn_w fn_w_bn_0"/>
    <route id="bg_291" edges="bs_4_fs_m2 fs_m2_i3_fs"/>
    <route id="bg_292" edges="i1_fs_fs_m1 fs_m1_i2_fs"/>
    <route id="bg_293" edges="i1_e_mrg_i1_e_acc i1_e_acc_i2_e_dec i2_e_dec_i2_e_div i2_e_off"/>
    <route id="bg_294" edges="bs_4_bs_3 bs_3_bs_2"/>
    <route id="bg_295" edges="i1_fs_i1_ts i1_ts_i1_tn i1_tn_i1_fn"/>
    <route id="bg_296" edges="bn_2_bn_3 bn_3_bn_4"/>
    <route id="bg_297" edges="i2_e_acc_i3_e_dec i3_e_dec_i3_e_div i3_e_off"/>
    <route id="bg_298" edges="i2_e_off i2_ts_i2_fs i2_fs_fs_m1"/>
    <route id="bg_299" edges="i3_e_acc_hw_e hw_e_fs_e"/>
    <route id="ego_random_0" edges="hw_w_i1_e_dec i1_e_dec_i1_e_div"/>
    <route id="ego_random_1" edges="i3_w_acc_i2_w_dec i2_w_dec_i2_w_div"/>
    <route id="ego_random_2" edges="hw_w_i1_e_dec i1_e_dec_i1_e_div"/>
    <route id="ego_random_3" edges="i1_e_mrg_i1_e_acc i1_e_acc_i2_e_dec"/>
    <route id="ego_random_4" edges="i1_e_mrg_i1_e_acc i1_e_acc_i2_e_dec"/>
    <route id="ego_random_5" edges="i3_tn_i3_fn i3_fn_bn_5"/>
    <route id="ego_random_6" edges="bs_1_i1_fs i1_fs_i1_ts"/>
    <route id="ego_random_7" edges="i3_w_mrg_i3_w_acc i3_w_acc_i2_w_dec"/>
    <route id="ego_random_8" edges="i1_w_mrg_i1_w_acc i1_w_acc_hw_w"/>
    <route id="ego_random_9" edges="i3_e_mrg_i3_e_acc i3_e_acc_hw_e"/>
    <route id="ego_random_10" edges="i2_e_mrg_i2_e_acc i2_e_acc_i3_e_dec"/>
    <route id="ego_random_11" edges="i3_w_mrg_i3_w_acc i3_w_acc_i2_w_dec"/>
    <route id="ego_random_12" edges="i1_e_mrg_i1_e_acc i1_e_acc_i2_e_dec"/>
    <route id="ego_random_13" edges="i1_e_mrg_i1_e_acc i1_e_acc_i2_e_dec"/>
    <route id="ego_random_14" edges="i1_e_mrg_i1_e_acc i1_e_acc_i2_e_dec"/>
    <route id="ego_random_15" edges="bs_3_i2_fs i2_fs_i2_ts"/>
    <route id="ego_random_16" edges="i1_tn_i1_fn i1_fn_bn_1"/>
    <route id="ego_random_17" edges="i1_e_acc_i2_e_dec i2_e_dec_i2_e_div"/>
    <route id="ego_random_18" edges="i1_w_mrg_i1_w_acc i1_w_acc_hw_w"/>
    <route id="ego_random_19" edges="hw_e_i3_w_dec i3_w_dec_i3_w_div"/>
    <route id="ego_random_20" edges="i1_e_mrg_i1_e_acc i1_e_acc_i2_e_dec"/>
    <route id="ego_random_21" edges="i3_w_mrg_i3_w_acc i3_w_acc_i2_w_dec"/>
    <route id="ego_random_22" edges="i3_e_mrg_i3_e_acc i3_e_acc_hw_e"/>
    <route id="ego_random_23" edges="i3_w_acc_i2_w_dec i2_w_dec_i2_w_div"/>
    <route id="ego_random_24" edges="hw_e_i3_w_dec i3_w_dec_i3_w_div"/>
    <route id="ego_random_25" edges="i2_e_acc_i3_e_dec i3_e_dec_i3_e_div"/>
    <route id="ego_random_26" edges="i1_w_mrg_i1_w_acc i1_w_acc_hw_w"/>
    <route id="ego_random_27" edges="i3_e_mrg_i3_e_acc i3_e_acc_hw_e"/>
    <route id="ego_random_28" edges="i1_tn_i1_fn i1_fn_bn_1"/>
    <route id="ego_random_29" edges="hw_e_i3_w_dec i3_w_dec_i3_w_div"/>
    <route id="ego_random_30" edges="i2_w_acc_i1_w_dec i1_w_dec_i1_w_div"/>
    <route id="ego_random_31" edges="i3_w_acc_i2_w_dec i2_w_dec_i2_w_div"/>
    <route id="ego_random_32" edges="i2_w_acc_i1_w_dec i1_w_dec_i1_w_div"/>
    <route id="ego_random_33" edges="i1_e_acc_i2_e_dec i2_e_dec_i2_e_div"/>
    <route id="ego_random_34" edges="i2_e_acc_i3_e_dec i3_e_dec_i3_e_div"/>
    <route id="ego_random_35" edges="i2_e_mrg_i2_e_acc i2_e_acc_i3_e_dec"/>
    <route id="ego_random_36" edges="i1_e_acc_i2_e_dec i2_e_dec_i2_e_div"/>
    <route id="ego_random_37" edges="i2_w_mrg_i2_w_acc i2_w_acc_i1_w_dec"/>
    <route id="ego_random_38" edges="i2_w_mrg_i2_w_acc i2_w_acc_i1_w_dec"/>
    <route id="ego_random_39" edges="i1_w_mrg_i1_w_acc i1_w_acc_hw_w"/>
    <route id="ego_random_40" edges="i1_w_mrg_i1_w_acc i1_w_acc_hw_w"/>
    <route id="ego_random_41" edges="i1_w_mrg_i1_w_acc i1_w_acc_hw_w"/>
    <route id="ego_random_42" edges="i1_w_mrg_i1_w_acc i1_w_acc_hw_w"/>
    <route id="ego_random_43" edges="hw_e_i3_w_dec i3_w_dec_i3_w_div"/>
    <route id="ego_random_44" edges="i3_tn_i3_fn i3_fn_bn_5"/>
    <route id="ego_random_45" edges="i3_w_mrg_i3_w_acc i3_w_acc_i2_w_dec"/>
    <route id="ego_random_46" edges="i1_w_mrg_i1_w_acc i1_w_acc_hw_w"/>
    <route id="ego_random_47" edges="i2_w_mrg_i2_w_acc i2_w_acc_i1_w_dec"/>
    <route id="ego_random_48" edges="i1_e_mrg_i1_e_acc i1_e_acc_i2_e_dec"/>
    <route id="ego_random_49" edges="i3_e_mrg_i3_e_acc i3_e_acc_hw_e"/>
    <route id="ego_random_50" edges="hw_e_i3_w_dec i3_w_dec_i3_w_div"/>
    <route id="ego_random_51" edges="hw_w_i1_e_dec i1_e_dec_i1_e_div"/>
    <route id="ego_random_52" edges="i2_ts_i2_fs i2_fs_bs_3"/>
    <route id="ego_random_53" edges="i3_w_mrg_i3_w_acc i3_w_acc_i2_w_dec"/>
    <route id="ego_random_54" edges="i3_w_mrg_i3_w_acc i3_w_acc_i2_w_dec"/>
    <route id="ego_random_55" edges="i3_w_acc_i2_w_dec i2_w_dec_i2_w_div"/>
    <route id="ego_random_56" edges="hw_w_i1_e_dec i1_e_dec_i1_e_div"/>
    <route id="ego_random_57" edges="bn_5_i3_fn i3_fn_i3_tn"/>
    <route id="ego_random_58" edges="i1_w_mrg_i1_w_acc i1_w_acc_hw_w"/>
    <route id="ego_random_59" edges="hw_w_i1_e_dec i1_e_dec_i1_e_div"/>
    <route id="ego_random_60" edges="i3_w_mrg_i3_w_acc i3_w_acc_i2_w_dec"/>
    <route id="ego_random_61" edges="i2_w_acc_i1_w_dec i1_w_dec_i1_w_div"/>
    <route id="ego_random_62" edges="i1_tn_i1_fn i1_fn_bn_1"/>
    <route id="ego_random_63" edges="i1_e_mrg_i1_e_acc i1_e_acc_i2_e_dec"/>
    <route id="ego_random_64" edges="bn_5_i3_fn i3_fn_i3_tn"/>
    <route id="ego_random_65" edges="i1_w_mrg_i1_w_acc i1_w_acc_hw_w"/>
    <route id="ego_random_66" edges="bn_3_i2_fn i2_fn_i2_tn"/>
    <route id="ego_random_67" edges="i2_w_acc_i1_w_dec i1_w_dec_i1_w_div"/>
    <route id="ego_random_68" edges="bn_5_i3_fn i3_fn_i3_tn"/>
    <route id="ego_random_69" edges="i1_w_mrg_i1_w_acc i1_w_acc_hw_w"/>
    <route id="ego_random_70" edges="i2_w_mrg_i2_w_acc i2_w_acc_i1_w_dec"/>
    <route id="ego_random_71" edges="i2_e_mrg_i2_e_acc i2_e_acc_i3_e_dec"/>
    <route id="ego_random_72" edges="i2_w_acc_i1_w_dec i1_w_dec_i1_w_div"/>
    <route id="ego_random_73" edges="hw_w_i1_e_dec i1_e_dec_i1_e_div"/>
    <route id="ego_random_74" edges="i1_w_mrg_i1_w_acc i1_w_acc_hw_w"/>
    <route id="ego_random_75" edges="i1_w_mrg_i1_w_acc i1_w_acc_hw_w"/>
    <route id="ego_random_76" edges="i1_ts_i1_fs i1_fs_bs_1"/>
    <route id="ego_random_77" edges="i2_e_mrg_i2_e_acc i2_e_acc_i3_e_dec"/>
    <route id="ego_random_78" edges="i1_w_mrg_i1_w_acc i1_w_acc_hw_w"/>
    <route id="ego_random_79" edges="i1_w_mrg_i1_w_acc i1_w_acc_hw_w"/>
    <route id="ego_random_80" edges="hw_w_i1_e_dec i1_e_dec_i1_e_div"/>
    <route id="ego_random_81" edges="hw_w_i1_e_dec i1_e_dec_i1_e_div"/>
    <route id="ego_random_82" edges="i2_tn_i2_fn i2_fn_bn_3"/>
    <route id="ego_random_83" edges="i1_e_mrg_i1_e_acc i1_e_acc_i2_e_dec"/>
    <route id="ego_random_84" edges="hw_e_i3_w_dec i3_w_dec_i3_w_div"/>
    <route id="ego_random_85" edges="i3_w_acc_i2_w_dec i2_w_dec_i2_w_div"/>
    <route id="ego_random_86" edges="i3_tn_i3_fn i3_fn_bn_5"/>
    <route id="ego_random_87" edges="i3_w_acc_i2_w_dec i2_w_dec_i2_w_div"/>
    <route id="ego_random_88" edges="i3_w_mrg_i3_w_acc i3_w_acc_i2_w_dec"/>
    <route id="ego_random_89" edges="i2_e_mrg_i2_e_acc i2_e_acc_i3_e_dec"/>
    <route id="ego_random_90" edges="i1_w_mrg_i1_w_acc i1_w_acc_hw_w"/>
    <route id="ego_random_91" edges="hw_e_i3_w_dec i3_w_dec_i3_w_div"/>
    <route id="ego_random_92" edges="i1_w_mrg_i1_w_acc i1_w_acc_hw_w"/>
    <route id="ego_random_93" edges="i2_w_acc_i1_w_dec i1_w_dec_i1_w_div"/>
    <route id="ego_random_94" edges="i2_e_acc_i3_e_dec i3_e_dec_i3_e_div"/>
    <route id="ego_random_95" edges="i3_w_acc_i2_w_dec i2_w_dec_i2_w_div"/>
    <route id="ego_random_96" edges="i3_e_mrg_i3_e_acc i3_e_acc_hw_e"/>
    <route id="ego_random_97" edges="hw_w_i1_e_dec i1_e_dec_i1_e_div"/>
    <route id="ego_random_98" edges="i1_w_mrg_i1_w_acc i1_w_acc_hw_w"/>
    <route id="ego_random_99" edges="i1_e_acc_i2_e_dec i2_e_dec_i2_e_div"/>
</routes>
