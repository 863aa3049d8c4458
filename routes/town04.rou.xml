<?xml version="1.0" encoding="UTF-8"?>
<!-- route pools for networks/town04/town04.net.xml, made by egads routes (seed 2026) -->
<routes>
    <route id="bg_0" edges="g2_2_g2_3 g2_3_g1_3 g1_3_g0_3"/>
    <route id="bg_1" edges="n_in_on n_in_mrg_n_in_acc"/>
    <route id="bg_2" edges="g6_2_g6_3 g6_3_g6_4 g6_4_g5_4"/>
    <route id="bg_3" edges="n_out_acc_w_out_dec w_out_dec_w_out_div"/>
    <route id="bg_4" edges="g3_3_g4_3 g4_3_g4_2 g4_2_g3_2"/>
    <route id="bg_5" edges="g2_3_g1_3 g1_3_g1_4 g1_4_g0_4"/>
    <route id="bg_6" edges="g6_0_g6_1 g6_1_g5_1 g5_1_g5_2"/>
    <route id="bg_7" edges="g4_1_g3_1 g3_1_g2_1 g2_1_g2_2"/>
    <route id="bg_8" edges="g3_0_ts_in ts_in_ts_out s_out_on"/>
    <route id="bg_9" edges="g6_0_g5_0 g5_0_g4_0 g4_0_g3_0"/>
    <route id="bg_10" edges="tw_out_tw_in w_in_on"/>
    <route id="bg_11" edges="e_in_div_e_in_mrg e_in_mrg_e_in_acc"/>
    <route id="bg_12" edges="g6_2_g6_3 g6_3_g6_4 g6_4_g5_4"/>
    <route id="bg_13" edges="tn_out_tn_in tn_in_g3_4 g3_4_g2_4"/>
    <route id="bg_14" edges="g1_4_g0_4 g0_4_g0_3 g0_3_g0_2"/>
    <route id="bg_15" edges="e_in_acc_s_in_dec s_in_dec_s_in_div"/>
    <route id="bg_16" edges="g5_4_g4_4 g4_4_g3_4 g3_4_g2_4"/>
    <route id="bg_17" edges="g4_4_g5_4 g5_4_g4_3 g4_3_g4_2"/>
    <route id="bg_18" edges="g3_2_g3_3 g3_3_g2_3 g2_3_g2_2"/>
    <route id="bg_19" edges="g1_1_g1_2 g1_2_g1_3 g1_3_g0_3"/>
    <route id="bg_20" edges="g0_3_g1_3 g1_3_g1_2 g1_2_g1_1"/>
    <route id="bg_21" edges="te_out_te_in e_in_on"/>
    <route id="bg_22" edges="n_in_mrg_n_in_acc n_in_acc_e_in_dec"/>
    <route id="bg_23" edges="g0_4_g1_4 g1_4_g2_4 g2_4_g3_4"/>
    <route id="bg_24" edges="s_in_acc_w_in_dec w_in_dec_w_in_div"/>
    <route id="bg_25" edges="g3_4_g2_4 g2_4_g1_4 g1_4_g0_4"/>
    <route id="bg_26" edges="g2_2_g2_3 g2_3_g1_3 g1_3_g1_2"/>
    <route id="bg_27" edges="g2_2_g2_1 g2_1_g2_0 g2_0_g3_0"/>
    <route id="bg_28" edges="s_in_acc_w_in_dec w_in_dec_w_in_div"/>
    <route id="bg_29" edges="s_out_off ts_out_ts_in"/>
    <route id="bg_30" edges="g1_1_g0_1 g0_1_g0_2 g0_2_g0_3"/>
    <route id="bg_31" edges="w_out_dec_w_out_div w_out_div_w_out_mrg"/>
    <route id="bg_32" edges="g4_4_g5_4 g5_4_g5_3 g5_3_g5_2"/>
    <route id="bg_33" edges="g1_1_g2_1 g2_1_g2_0 g2_0_g3_0"/>
    <route id="bg_34" edges="g6_1_g6_0 g6_0_g5_0 g5_0_g4_0"/>
    <route id="bg_35" edges="g3_0_g2_0 g2_0_g2_1 g2_1_g1_1"/>
    <route id="bg_36" edges="n_out_dec_n_out_div n_out_off"/>
    <route id="bg_37" edges="g4_3_g5_4 g5_4_g6_4 g6_4_g6_3"/>
    <route id="bg_38" edges="g1_1_g2_1 g2_1_g2_2 g2_2_g3_2"/>
    <route id="bg_39" edges="s_out_dec_s_out_div s_out_off"/>
    <route id="bg_40" edges="e_in_dec_e_in_div e_in_div_e_in_mrg"/>
    <route id="bg_41" edges="g4_3_g5_4 g5_4_g5_3 g5_3_g5_2"/>
    <route id="bg_42" edges="g1_1_g1_0 g1_0_g2_0 g2_0_g2_1"/>
    <route id="bg_43" edges="e_out_mrg_e_out_acc e_out_acc_n_out_dec"/>
    <route id="bg_44" edges="g3_4_g4_4 g4_4_g5_4 g5_4_g4_3"/>
    <route id="bg_45" edges="g4_2_g4_1 g4_1_g5_1 g5_1_g6_1"/>
    <route id="bg_46" edges="g2_1_g3_1 g3_1_g3_2 g3_2_g4_2"/>
    <route id="bg_47" edges="n_in_div_n_in_mrg n_in_mrg_n_in_acc"/>
    <route id="bg_48" edges="g0_2_tw_in w_in_on w_in_mrg_w_in_acc"/>
    <route id="bg_49" edges="g3_3_g4_3 g4_3_g4_2 g4_2_g3_2"/>
    <route id="bg_50" edges="g0_0_g1_0 g1_0_g2_0 g2_0_g2_1"/>
    <route id="bg_51" edges="g1_3_g0_3 g0_3_g0_2 g0_2_tw_in w_in_on"/>
    <route id="bg_52" edges="e_out_mrg_e_out_acc e_out_acc_n_out_dec"/>
    <route id="bg_53" edges="g6_2_g6_3 g6_3_g5_3 g5_3_g5_2"/>
    <route id="bg_54" edges="g3_2_g3_1 g3_1_g2_1 g2_1_g2_2"/>
    <route id="bg_55" edges="g2_0_g1_0 g1_0_g1_1 g1_1_g1_2"/>
    <route id="bg_56" edges="ts_in_g3_0 g3_0_g2_0 g2_0_g2_1 g2_1_g1_1"/>
    <route id="bg_57" edges="g2_4_g1_4 g1_4_g0_4 g0_4_g0_3"/>
    <route id="bg_58" edges="g3_4_g4_4 g4_4_g5_4 g5_4_g6_4"/>
    <route id="bg_59" edges="g0_4_g1_4 g1_4_g2_4 g2_4_g3_4"/>
    <route id="bg_60" edges="g4_1_g3_1 g3_1_g2_1 g2_1_g2_0"/>
    <route id="bg_61" edges="g2_3_g1_3 g1_3_g0_3 g0_3_g0_2"/>
    <route id="bg_62" edges="g6_0_g5_0 g5_0_g4_0 g4_0_g3_0"/>
    <route id="bg_63" edges="g1_2_g2_2 g2_2_g2_3 g2_3_g1_3"/>
    <route id="bg_64" edges="e_in_acc_s_in_dec s_in_dec_s_in_div"/>
    <route id="bg_65" edges="g1_2_g1_1 g1_1_g1_0 g1_0_g2_0"/>
    <route id="bg_66" edges="g2_0_g3_0 g3_0_g4_0 g4_0_g5_0"/>
    <route id="bg_67" edges="g1_0_g0_0 g0_0_g0_1 g0_1_g1_1"/>
    <route id="bg_68" edges="w_in_dec_w_in_div w_in_off w_in_on"/>
    <route id="bg_69" edges="n_out_dec_n_out_div n_out_div_n_out_mrg"/>
    <route id="bg_70" edges="tn_in_tn_out n_out_on"/>
    <route id="bg_71" edges="g1_3_g1_2 g1_2_g1_1 g1_1_g2_2"/>
    <route id="bg_72" edges="g1_1_g0_1 g0_1_g0_0 g0_0_g1_0"/>
    <route id="bg_73" edges="tn_out_tn_in tn_in_g3_4 g3_4_g3_3"/>
    <route id="bg_74" edges="g5_2_g5_3 g5_3_g5_4 g5_4_g4_3"/>
    <route id="bg_75" edges="n_out_on n_out_mrg_n_out_acc"/>
    <route id="bg_76" edges="w_in_dec_w_in_div w_in_div_w_in_mrg"/>
    <route id="bg_77" edges="n_in_acc_e_in_dec e_in_dec_e_in_div"/>
    <route id="bg_78" edges="e_out_acc_n_out_dec n_out_dec_n_out_div"/>
    <route id="bg_79" edges="s_out_acc_e_out_dec e_out_dec_e_out_div"/>
    <route id="bg_80" edges="g3_4_g3_3 g3_3_g3_2 g3_2_g4_2"/>
    <route id="bg_81" edges="g4_1_g5_1 g5_1_g6_1 g6_1_g6_2"/>
    <route id="bg_82" edges="g6_2_g6_3 g6_3_g6_4 g6_4_g5_4"/>
    <route id="bg_83" edges="g2_4_g1_4 g1_4_g1_3 g1_3_g1_2"/>
    <route id="bg_84" edges="g4_4_g3_4 g3_4_g2_4 g2_4_g1_4"/>
    <route id="bg_85" edges="g4_1_g3_1 g3_1_g3_0 g3_0_g4_0"/>
    <route id="bg_86" edges="g4_1_g4_2 g4_2_g3_2 g3_2_g3_3"/>
    <route id="bg_87" edges="e_in_div_e_in_mrg e_in_mrg_e_in_acc"/>
    <route id="bg_88" edges="n_out_acc_w_out_dec w_out_dec_w_out_div"/>
    <route id="bg_89" edges="e_in_acc_s_in_dec s_in_dec_s_in_div"/>
    <route id="bg_90" edges="g6_1_g6_0 g6_0_g5_0 g5_0_g4_0"/>
    <route id="bg_91" edges="g3_1_g3_2 g3_2_g2_2 g2_2_g2_1"/>
    <route id="bg_92" edges="g1_2_g2_2 g2_2_g3_2 g3_2_g3_1"/>
    <route id="bg_93" edges="n_out_mrg_n_out_acc n_out_acc_w_out_dec"/>
    <route id="bg_94" edges="n_in_mrg_n_in_acc n_in_acc_e_in_dec"/>
    <route id="bg_95" edges="g1_3_g2_3 g2_3_g3_3 g3_3_g3_4"/>
    <route id="bg_96" edges="g3_2_g4_2 g4_2_g4_3 g4_3_g3_3"/>
    <route id="bg_97" edges="g3_3_g3_4 g3_4_g4_4 g4_4_g5_4"/>
    <route id="bg_98" edges="n_in_mrg_n_in_acc n_in_acc_e_in_dec"/>
    <route id="bg_99" edges="s_out_off s_out_on"/>
    <route id="bg_100" edges="g1_3_g1_4 g1_4_g0_4 g0_4_g0_3"/>
    <route id="bg_101" edges="g2_2_g2_1 g2_1_g3_1 g3_1_g3_2"/>
    <route id="bg_102" edges="g4_1_g3_1 g3_1_g2_1 g2_1_g2_0"/>
    <route id="bg_103" edges="e_out_off te_out_te_in"/>
    <route id="bg_104" edges="n_in_div_n_in_mrg n_in_mrg_n_in_acc"/>
    <route id="bg_105" edges="g2_2_g1_1 g1_1_g1_2 g1_2_g0_2"/>
    <route id="bg_106" edges="g5_3_g5_4 g5_4_g4_4 g4_4_g3_4"/>
    <route id="bg_107" edges="g1_4_g2_4 g2_4_g3_4 g3_4_g4_4"/>
    <route id="bg_108" edges="w_in_on w_in_mrg_w_in_acc w_in_acc_n_in_dec"/>
    <route id="bg_109" edges="n_in_mrg_n_in_acc n_in_acc_e_in_dec"/>
    <route id="bg_110" edges="tn_in_tn_out n_out_on"/>
    <route id="bg_111" edges="g1_4_g1_3 g1_3_g1_2 g1_2_g0_2"/>
    <route id="bg_112" edges="g4_2_g4_3 g4_3_g5_4 g5_4_g6_4"/>
    <route id="bg_113" edges="g5_3_g5_4 g5_4_g4_4 g4_4_g3_4"/>
    <route id="bg_114" edges="n_out_div_n_out_mrg n_out_mrg_n_out_acc"/>
    <route id="bg_115" edges="te_in_te_out e_out_on"/>
    <route id="bg_116" edges="g1_1_g0_1 g0_1_g0_0 g0_0_g1_0"/>
    <route id="bg_117" edges="g1_4_g1_3 g1_3_g1_2 g1_2_g0_2"/>
    <route id="bg_118" edges="s_out_off ts_out_ts_in"/>
    <route id="bg_119" edges="g5_2_g4_2 g4_2_g4_3 g4_3_g3_3"/>
    <route id="bg_120" edges="g5_2_g4_2 g4_2_g4_3 g4_3_g3_3"/>
    <route id="bg_121" edges="w_in_mrg_w_in_acc w_in_acc_n_in_dec"/>
    <route id="bg_122" edges="w_out_off tw_out_tw_in"/>
    <route id="bg_123" edges="g3_2_g4_2 g4_2_g4_3 g4_3_g3_3"/>
    <route id="bg_124" edges="g2_0_g1_0 g1_0_g0_0 g0_0_g0_1"/>
    <route id="bg_125" edges="g2_3_g2_2 g2_2_g2_1 g2_1_g2_0"/>
    <route id="bg_126" edges="g0_3_g0_4 g0_4_g1_4 g1_4_g1_3"/>
    <route id="bg_127" edges="g4_3_g5_4 g5_4_g6_4 g6_4_g6_3"/>
    <route id="bg_128" edges="g3_3_g3_4 g3_4_g2_4 g2_4_g1_4"/>
    <route id="bg_129" edges="w_in_acc_n_in_dec n_in_dec_n_in_div"/>
    <route id="bg_130" edges="te_in_g6_2 g6_2_g5_2 g5_2_g5_1 g5_1_g6_1"/>
    <route id="bg_131" edges="g1_4_g0_4 g0_4_g0_3 g0_3_g1_3"/>
    <route id="bg_132" edges="g1_2_g0_2 g0_2_tw_in tw_in_tw_out"/>
    <route id="bg_133" edges="e_out_on e_out_mrg_e_out_acc e_out_acc_n_out_dec"/>
    <route id="bg_134" edges="g3_4_tn_in n_in_on n_in_mrg_n_in_acc"/>
    <route id="bg_135" edges="g2_2_g3_2 g3_2_g4_2 g4_2_g4_1"/>
    <route id="bg_136" edges="g3_0_g2_0 g2_0_g2_1 g2_1_g2_2"/>
    <route id="bg_137" edges="e_out_mrg_e_out_acc e_out_acc_n_out_dec"/>
    <route id="bg_138" edges="g3_0_g4_0 g4_0_g5_0 g5_0_g6_0"/>
    <route id="bg_139" edges="g5_4_g4_4 g4_4_g3_4 g3_4_g2_4"/>
    <route id="bg_140" edges="g5_2_g5_3 g5_3_g5_4 g5_4_g6_4"/>
    <route id="bg_141" edges="g6_1_g6_2 g6_2_g6_3 g6_3_g6_4"/>
    <route id="bg_142" edges="w_in_on w_in_mrg_w_in_acc w_in_acc_n_in_dec"/>
    <route id="bg_143" edges="g6_2_g6_3 g6_3_g6_4 g6_4_g5_4"/>
    <route id="bg_144" edges="s_out_off ts_out_ts_in"/>
    <route id="bg_145" edges="g5_2_g4_2 g4_2_g3_2 g3_2_g3_3"/>
    <route id="bg_146" edges="g0_4_g0_3 g0_3_g1_3 g1_3_g1_4"/>
    <route id="bg_147" edges="tw_out_tw_in tw_in_g0_2 g0_2_g1_2"/>
    <route id="bg_148" edges="e_out_off te_out_te_in"/>
    <route id="bg_149" edges="g2_1_g3_1 g3_1_g4_1 g4_1_g5_1"/>
    <route id="bg_150" edges="n_out_off n_out_on"/>
    <route id="bg_151" edges="g0_0_g0_1 g0_1_g0_2 g0_2_g1_2"/>
    <route id="bg_152" edges="g0_3_g0_4 g0_4_g1_4 g1_4_g1_3"/>
    <route id="bg_153" edges="g4_3_g3_3 g3_3_g3_4 g3_4_tn_in"/>
    <route id="bg_154" edges="g4_0_g5_0 g5_0_g6_0 g6_0_g6_1"/>
    <route id="bg_155" edges="g4_2_g3_2 g3_2_g3_1 g3_1_g3_0"/>
    <route id="bg_156" edges="g1_1_g2_2 g2_2_g3_2 g3_2_g4_2"/>
    <route id="bg_157" edges="s_in_on s_in_mrg_s_in_acc"/>
    <route id="bg_158" edges="w_in_div_w_in_mrg w_in_mrg_w_in_acc"/>
    <route id="bg_159" edges="s_out_on s_out_mrg_s_out_acc"/>
    <route id="bg_160" edges="g1_3_g2_3 g2_3_g3_3 g3_3_g3_4"/>
    <route id="bg_161" edges="s_in_dec_s_in_div s_in_off"/>
    <route id="bg_162" edges="g1_0_g2_0 g2_0_g3_0 g3_0_ts_in ts_in_ts_out"/>
    <route id="bg_163" edges="g3_1_g2_1 g2_1_g2_2 g2_2_g1_1"/>
    <route id="bg_164" edges="g2_2_g2_3 g2_3_g1_3 g1_3_g1_4"/>
    <route id="bg_165" edges="e_out_mrg_e_out_acc e_out_acc_n_out_dec"/>
    <route id="bg_166" edges="g0_2_g1_2 g1_2_g1_1 g1_1_g1_0"/>
    <route id="bg_167" edges="g2_3_g1_3 g1_3_g0_3 g0_3_g0_4"/>
    <route id="bg_168" edges="tn_out_tn_in tn_in_g3_4 g3_4_g2_4"/>
    <route id="bg_169" edges="g2_0_g3_0 g3_0_ts_in ts_in_ts_out"/>
    <route id="bg_170" edges="s_out_div_s_out_mrg s_out_mrg_s_out_acc"/>
    <route id="bg_171" edges="g3_1_g2_1 g2_1_g2_2 g2_2_g3_2"/>
    <route id="bg_172" edges="e_in_mrg_e_in_acc e_in_acc_s_in_dec"/>
    <route id="bg_173" edges="ts_out_ts_in s_in_on"/>
    <route id="bg_174" edges="g4_0_g4_1 g4_1_g3_1 g3_1_g3_2"/>
    <route id="bg_175" edges="g6_4_g5_4 g5_4_g5_3 g5_3_g6_3"/>
    <route id="bg_176" edges="g2_0_g2_1 g2_1_g2_2 g2_2_g1_1"/>
    <route id="bg_177" edges="te_out_te_in e_in_on"/>
    <route id="bg_178" edges="g3_4_g2_4 g2_4_g1_4 g1_4_g0_4"/>
    <route id="bg_179" edges="g2_4_g1_4 g1_4_g0_4 g0_4_g0_3"/>
    <route id="bg_180" edges="g2_0_g1_0 g1_0_g0_0 g0_0_g0_1"/>
    <route id="bg_181" edges="g5_4_g4_4 g4_4_g3_4 g3_4_g2_4"/>
    <route id="bg_182" edges="tn_in_g3_4 g3_4_g2_4 g2_4_g1_4 g1_4_g1_3"/>
    <route id="bg_183" edges="g0_1_g0_2 g0_2_tw_in w_in_on"/>
    <route id="bg_184" edges="te_out_te_in te_in_g6_2 g6_2_g6_1"/>
    <route id="bg_185" edges="s_in_mrg_s_in_acc s_in_acc_w_in_dec"/>
    <route id="bg_186" edges="g2_0_g2_1 g2_1_g3_1 g3_1_g3_0"/>
    <route id="bg_187" edges="g6_2_g6_1 g6_1_g6_0 g6_0_g5_0"/>
    <route id="bg_188" edges="g3_0_g3_1 g3_1_g4_1 g4_1_g4_2"/>
    <route id="bg_189" edges="w_out_acc_s_out_dec s_out_dec_s_out_div"/>
    <route id="bg_190" edges="g6_0_g6_1 g6_1_g5_1 g5_1_g5_2"/>
    <route id="bg_191" edges="w_in_mrg_w_in_acc w_in_acc_n_in_dec"/>
    <route id="bg_192" edges="g0_3_g1_3 g1_3_g1_4 g1_4_g2_4"/>
    <route id="bg_193" edges="g5_4_g4_3 g4_3_g3_3 g3_3_g3_2"/>
    <route id="bg_194" edges="g4_4_g5_4 g5_4_g4_3 g4_3_g3_3"/>
    <route id="bg_195" edges="n_out_div_n_out_mrg n_out_mrg_n_out_acc"/>
    <route id="bg_196" edges="w_in_on w_in_mrg_w_in_acc w_in_acc_n_in_dec"/>
    <route id="bg_197" edges="g5_2_g6_2 g6_2_te_in te_in_te_out"/>
    <route id="bg_198" edges="w_out_on w_out_mrg_w_out_acc w_out_acc_s_out_dec"/>
    <route id="bg_199" edges="g1_1_g1_0 g1_0_g0_0 g0_0_g0_1"/>
    <route id="bg_200" edges="g1_0_g0_0 g0_0_g0_1 g0_1_g1_1"/>
    <route id="bg_201" edges="g3_4_g4_4 g4_4_g5_4 g5_4_g4_3"/>
    <route id="bg_202" edges="s_in_dec_s_in_div s_in_off"/>
    <route id="bg_203" edges="g3_2_g4_2 g4_2_g5_2 g5_2_g5_1"/>
    <route id="bg_204" edges="g1_0_g0_0 g0_0_g0_1 g0_1_g1_1"/>
    <route id="bg_205" edges="g0_0_g0_1 g0_1_g0_2 g0_2_g1_2"/>
    <route id="bg_206" edges="g4_1_g5_1 g5_1_g5_2 g5_2_g4_2"/>
    <route id="bg_207" edges="s_in_dec_s_in_div s_in_div_s_in_mrg"/>
    <route id="bg_208" edges="e_out_dec_e_out_div e_out_off te_out_te_in"/>
    <route id="bg_209" edges="g2_0_g2_1 g2_1_g3_1 g3_1_g3_2"/>
    <route id="bg_210" edges="g4_2_g4_3 g4_3_g5_4 g5_4_g5_3"/>
    <route id="bg_211" edges="g5_4_g4_3 g4_3_g3_3 g3_3_g3_2"/>
    <route id="bg_212" edges="g0_2_g1_2 g1_2_g1_1 g1_1_g0_1"/>
    <route id="bg_213" edges="g2_2_g2_3 g2_3_g3_3 g3_3_g3_2"/>
    <route id="bg_214" edges="g0_2_g0_3 g0_3_g1_3 g1_3_g2_3"/>
    <route id="bg_215" edges="g4_3_g3_3 g3_3_g3_2 g3_2_g3_1"/>
    <route id="bg_216" edges="g1_2_g2_2 g2_2_g2_1 g2_1_g3_1"/>
    <route id="bg_217" edges="g3_3_g2_3 g2_3_g2_2 g2_2_g1_2"/>
    <route id="bg_218" edges="g1_0_g1_1 g1_1_g0_1 g0_1_g0_0"/>
    <route id="bg_219" edges="g2_0_g1_0 g1_0_g0_0 g0_0_g0_1"/>
    <route id="bg_220" edges="ts_in_ts_out s_out_on"/>
    <route id="bg_221" edges="g4_3_g3_3 g3_3_g2_3 g2_3_g2_2"/>
    <route id="bg_222" edges="g5_3_g6_3 g6_3_g6_2 g6_2_g5_2"/>
    <route id="bg_223" edges="g0_1_g1_1 g1_1_g1_0 g1_0_g2_0"/>
    <route id="bg_224" edges="w_in_div_w_in_mrg w_in_mrg_w_in_acc"/>
    <route id="bg_225" edges="g3_4_g4_4 g4_4_g5_4 g5_4_g5_3"/>
    <route id="bg_226" edges="g1_4_g0_4 g0_4_g0_3 g0_3_g1_3"/>
    <route id="bg_227" edges="g4_1_g4_2 g4_2_g4_3 g4_3_g3_3"/>
    <route id="bg_228" edges="g3_4_g2_4 g2_4_g1_4 g1_4_g1_3"/>
    <route id="bg_229" edges="g0_1_g0_2 g0_2_g0_3 g0_3_g1_3"/>
    <route id="bg_230" edges="g2_0_g3_0 g3_0_g4_0 g4_0_g5_0"/>
    <route id="bg_231" edges="e_in_off te_in_g6_2 g6_2_g6_3"/>
    <route id="bg_232" edges="g2_2_g2_1 g2_1_g1_1 g1_1_g1_0"/>
    <route id="bg_233" edges="e_in_acc_s_in_dec s_in_dec_s_in_div"/>
    <route id="bg_234" edges="s_in_on s_in_mrg_s_in_acc"/>
    <route id="bg_235" edges="e_out_acc_n_out_dec n_out_dec_n_out_div"/>
    <route id="bg_236" edges="s_in_mrg_s_in_acc s_in_acc_w_in_dec"/>
    <route id="bg_237" edges="e_out_dec_e_out_div e_out_div_e_out_mrg"/>
    <route id="bg_238" edges="g1_1_g2_1 g2_1_g3_1 g3_1_g4_1"/>
    <route id="bg_239" edges="g6_0_g6_1 g6_1_g5_1 g5_1_g4_1"/>
    <route id="bg_240" edges="s_out_mrg_s_out_acc s_out_acc_e_out_dec"/>
    <route id="bg_241" edges="e_out_on e_out_mrg_e_out_acc e_out_acc_n_out_dec"/>
    <route id="bg_242" edges="g4_1_g3_1 g3_1_g2_1 g2_1_g1_1"/>
    <route id="bg_243" edges="g6_2_g6_3 g6_3_g6_4 g6_4_g5_4"/>
    <route id="bg_244" edges="g3_1_g3_0 g3_0_g4_0 g4_0_g4_1"/>
    <route id="bg_245" edges="e_out_off e_out_on e_out_mrg_e_out_acc"/>
    <route id="bg_246" edges="g5_4_g5_3 g5_3_g5_2 g5_2_g5_1"/>
    <route id="bg_247" edges="g2_1_g2_0 g2_0_g1_0 g1_0_g0_0"/>
    <route id="bg_248" edges="g2_2_g2_3 g2_3_g1_3 g1_3_g1_4"/>
    <route id="bg_249" edges="g3_3_g3_2 g3_2_g3_1 g3_1_g3_0"/>
    <route id="bg_250" edges="g1_3_g1_2 g1_2_g2_2 g2_2_g2_3"/>
    <route id="bg_251" edges="w_out_acc_s_out_dec s_out_dec_s_out_div"/>
    <route id="bg_252" edges="g3_3_g2_3 g2_3_g1_3 g1_3_g0_3"/>
    <route id="bg_253" edges="g6_4_g5_4 g5_4_g5_3 g5_3_g5_2"/>
    <route id="bg_254" edges="g2_0_g3_0 g3_0_g4_0 g4_0_g4_1"/>
    <route id="bg_255" edges="g0_3_g1_3 g1_3_g2_3 g2_3_g3_3"/>
    <route id="bg_256" edges="w_in_off tw_in_tw_out"/>
    <route id="bg_257" edges="g4_2_g4_3 g4_3_g5_4 g5_4_g5_3"/>
    <route id="bg_258" edges="g5_2_g4_2 g4_2_g4_1 g4_1_g3_1"/>
    <route id="bg_259" edges="g1_3_g2_3 g2_3_g2_2 g2_2_g2_1"/>
    <route id="bg_260" edges="g6_2_g5_2 g5_2_g4_2 g4_2_g4_1"/>
    <route id="bg_261" edges="tw_in_g0_2 g0_2_g1_2 g1_2_g1_1 g1_1_g2_1"/>
    <route id="bg_262" edges="g5_1_g6_1 g6_1_g6_2 g6_2_te_in e_in_on"/>
    <route id="bg_263" edges="g6_1_g6_0 g6_0_g5_0 g5_0_g4_0"/>
    <route id="bg_264" edges="g2_0_g3_0 g3_0_g3_1 g3_1_g4_1"/>
    <route id="bg_265" edges="g2_2_g3_2 g3_2_g3_3 g3_3_g4_3"/>
    <route id="bg_266" edges="g4_3_g5_4 g5_4_g5_3 g5_3_g5_2"/>
    <route id="bg_267" edges="te_in_te_out e_out_on"/>
    <route id="bg_268" edges="ts_out_ts_in ts_in_g3_0 g3_0_g4_0"/>
    <route id="bg_269" edges="g4_0_g5_0 g5_0_g6_0 g6_0_g6_1"/>
    <route id="bg_270" edges="w_out_div_w_out_mrg w_out_mrg_w_out_acc"/>
    <route id="bg_271" edges="g3_1_g3_2 g3_2_g3_3 g3_3_g3_4"/>
    <route id="bg_272" edges="g1_2_g1_1 g1_1_g0_1 g0_1_g0_0"/>
    <route id="bg_273" edges="w_in_div_w_in_mrg w_in_mrg_w_in_acc"/>
    <route id="bg_274" edges="e_out_on e_out_mrg_e_out_acc e_out_acc_n_out_dec"/>
    <route id="bg_275" edges="w_in_on w_in_mrg_w_in_acc w_in_acc_n_in_dec"/>
    <route id="bg_276" edges="g4_2_g4_1 g4_1_g3_1 g3_1_g3_2"/>
    <route id="bg_277" edges="g4_2_g4_3 g4_3_g3_3 g3_3_g2_3"/>
    <route id="bg_278" edges="g3_4_g4_4 g4_4_g5_4 g5_4_g6_4"/>
    <route id="bg_279" edges="g3_1_g3_2 g3_2_g4_2 g4_2_g5_2"/>
    <route id="bg_280" edges="g1_3_g2_3 g2_3_g3_3 g3_3_g3_2"/>
    <route id="bg_281" edges="w_out_acc_s_out_dec s_out_dec_s_out_div"/>
    <route id="bg_282" edges="g6_2_te_in e_in_on e_in_mrg_e_in_acc"/>
    <route id="bg_283" edges="g4_0_g4_1 g4_1_g4_2 g4_2_g4_3"/>
    <route id="bg_284" edges="g6_2_g6_1 g6_1_g5_1 g5_1_g4_1"/>
    <route id="bg_285" edges="g4_0_g3_0 g3_0_g3_1 g3_1_g2_1"/>
    <route id="bg_286" edges="w_out_on w_out_mrg_w_out_acc w_out_acc_s_out_dec"/>
    <route id="bg_287" edges="w_in_acc_n_in_dec n_in_dec_n_in_div"/>
    <route id="bg_288" edges="e_in_mrg_e_in_acc e_in_acc_s_in_dec"/>
    <route id="bg_289" edges="s_out_acc_e_out_dec e_out_dec_e_out_div"/>
    <route id="bg_290" edges="e_in_on e_in_mrg_e_in_acc e_in_acc_s_in_dec"/>
    <route id="bg_291" edges="g4_0_g3_0 g3_0_g2_0 g2_0_g1_0"/>
    <route id="bg_292" edges="g3_4_g3_3 g3_3_g2_3 g2_3_g1_3"/>
    <route id="bg_293" edges="g4_2_g3_2 g3_2_g3_1 g3_1_g2_1"/>
    <route id="bg_294" edges="g0_2_g0_1 g0_1_g0_0 g0_0_g1_0"/>
    <route id="bg_295" edges="g5_3_g6_3 g6_3_g6_4 g6_4_g5_4"/>
    <route id="bg_296" edges="g5_0_g6_0 g6_0_g6_1 g6_1_g5_1"/>
    <route id="bg_297" edges="g0_3_g0_2 g0_2_g1_2 g1_2_g2_2"/>
    <route id="bg_298" edges="g5_2_g5_1 g5_1_g4_1 g4_1_g3_1"/>
    <route id="bg_299" edges="g4_3_g5_4 g5_4_g5_3 g5_3_g6_3"/>
    <route id="ego_random_0" edges="g5_2_g6_2 g6_2_te_in"/>
    <route id="ego_random_1" edges="g2_2_g1_2 g1_2_g1_3"/>
    <route id="ego_random_2" edges="g6_2_g5_2 g5_2_g5_3"/>
    <route id="ego_random_3" edges="ts_in_g3_0 g3_0_g3_1"/>
    <route id="ego_random_4" edges="g5_2_g6_2 g6_2_te_in"/>
    <route id="ego_random_5" edges="g3_3_g3_4 g3_4_tn_in"/>
    <route id="ego_random_6" edges="g3_1_g3_0 g3_0_ts_in"/>
    <route id="ego_random_7" edges="g5_4_g4_4 g4_4_g3_4"/>
    <route id="ego_random_8" edges="ts_in_g3_0 g3_0_g4_0"/>
    <route id="ego_random_9" edges="g4_0_g3_0 g3_0_ts_in"/>
    <route id="ego_random_10" edges="g0_2_g0_3 g0_3_g1_3"/>
    <route id="ego_random_11" edges="g1_3_g1_2 g1_2_g0_2"/>
    <route id="ego_random_12" edges="g4_0_g3_0 g3_0_ts_in"/>
    <route id="ego_random_13" edges="g2_0_g3_0 g3_0_ts_in"/>
    <route id="ego_random_14" edges="g5_3_g6_3 g6_3_g6_2"/>
    <route id="ego_random_15" edges="g5_4_g4_4 g4_4_g3_4"/>
    <route id="ego_random_16" edges="g4_0_g3_0 g3_0_ts_in"/>
    <route id="ego_random_17" edges="g5_4_g4_4 g4_4_g3_4"/>
    <route id="ego_random_18" edges="g5_2_g6_2 g6_2_te_in"/>
    <route id="ego_random_19" edges="g5_3_g5_2 g5_2_g4_2"/>
    <route id="ego_random_20" edges="g4_4_g3_4 g3_4_tn_in"/>
    <route id="ego_random_21" edges="g6_3_g6_2 g6_2_te_in"/>
    <route id="ego_random_22" edges="g0_3_g0_2 g0_2_tw_in"/>
    <route id="ego_random_23" edges="tw_in_g0_2 g0_2_g0_1"/>
    <route id="ego_random_24" edges="tw_in_g0_2 g0_2_g1_2"/>
    <route id="ego_random_25" edges="g5_2_g4_2 g4_2_g4_3"/>
    <route id="ego_random_26" edges="tw_in_g0_2 g0_2_g0_3"/>
    <route id="ego_random_27" edges="ts_in_g3_0 g3_0_g4_0"/>
    <route id="ego_random_28" edges="g5_2_g4_2 g4_2_g4_3"/>
    <route id="ego_random_29" edges="tw_in_g0_2 g0_2_g1_2"/>
    <route id="ego_random_30" edges="g3_4_g4_4 g4_4_g5_4"/>
    <route id="ego_random_31" edges="g3_3_g3_4 g3_4_tn_in"/>
    <route id="ego_random_32" edges="g6_2_g5_2 g5_2_g5_3"/>
    <route id="ego_random_33" edges="g0_2_g0_3 g0_3_g1_3"/>
    <route id="ego_random_34" edges="g0_3_g0_2 g0_2_tw_in"/>
    <route id="ego_random_35" edges="tn_in_g3_4 g3_4_g4_4"/>
    <route id="ego_random_36" edges="g0_3_g1_3 g1_3_g1_2"/>
    <route id="ego_random_37" edges="g5_2_g4_2 g4_2_g4_3"/>
    <route id="ego_random_38" edges="g5_3_g6_3 g6_3_g6_2"/>
    <route id="ego_random_39" edges="tn_in_g3_4 g3_4_g2_4"/>
    <route id="ego_random_40" edges="g3_3_g3_4 g3_4_tn_in"/>
    <route id="ego_random_41" edges="g6_2_g5_2 g5_2_g5_3"/>
    <route id="ego_random_42" edges="tn_in_g3_4 g3_4_g4_4"/>
    <route id="ego_random_43" edges="te_in_g6_2 g6_2_g6_3"/>
    <route id="ego_random_44" edges="g4_0_g3_0 g3_0_ts_in"/>
    <route id="ego_random_45" edges="g1_3_g1_2 g1_2_g0_2"/>
    <route id="ego_random_46" edges="g6_2_g5_2 g5_2_g5_3"/>
    <route id="ego_random_47" edges="ts_in_g3_0 g3_0_g3_1"/>
    <route id="ego_random_48" edges="g3_3_g3_4 g3_4_tn_in"/>
    <route id="ego_random_49" edges="g6_1_g6_2 g6_2_te_in"/>
    <route id="ego_random_50" edges="g5_4_g4_4 g4_4_g3_4"/>
    <route id="ego_random_51" edges="g3_1_g3_0 g3_0_ts_in"/>
    <route id="ego_random_52" edges="g4_4_g3_4 g3_4_tn_in"/>
    <route id="ego_random_53" edges="te_in_g6_2 g6_2_g5_2"/>
    <route id="ego_random_54" edges="g5_4_g4_4 g4_4_g3_4"/>
    <route id="ego_random_55" edges="g5_2_g5_3 g5_3_g6_3"/>
    <route id="ego_random_56" edges="g5_4_g4_4 g4_4_g3_4"/>
    <route id="ego_random_57" edges="g6_1_g6_2 g6_2_te_in"/>
    <route id="ego_random_58" edges="g0_2_g0_3 g0_3_g1_3"/>
    <route id="ego_random_59" edges="g3_4_g4_4 g4_4_g5_4"/>
    <route id="ego_random_60" edges="ts_in_g3_0 g3_0_g2_0"/>
    <route id="ego_random_61" edges="g2_4_g3_4 g3_4_tn_in"/>
    <route id="ego_random_62" edges="g0_3_g0_2 g0_2_tw_in"/>
    <route id="ego_random_63" edges="ts_in_g3_0 g3_0_g2_0"/>
    <route id="ego_random_64" edges="tn_in_g3_4 g3_4_g3_3"/>
    <route id="ego_random_65" edges="g5_2_g5_3 g5_3_g6_3"/>
    <route id="ego_random_66" edges="g6_3_g6_2 g6_2_g5_2"/>
    <route id="ego_random_67" edges="ts_in_g3_0 g3_0_g4_0"/>
    <route id="ego_random_68" edges="g3_4_g4_4 g4_4_g5_4"/>
    <route id="ego_random_69" edges="g5_4_g4_4 g4_4_g3_4"/>
    <route id="ego_random_70" edges="tw_in_g0_2 g0_2_g1_2"/>
    <route id="ego_random_71" edges="g4_4_g3_4 g3_4_tn_in"/>
    <route id="ego_random_72" edges="tn_in_g3_4 g3_4_g2_4"/>
    <route id="ego_random_73" edges="tw_in_g0_2 g0_2_g0_1"/>
    <route id="ego_random_74" edges="g0_3_g0_2 g0_2_tw_in"/>
    <route id="ego_random_75" edges="g5_2_g5_3 g5_3_g6_3"/>
    <route id="ego_random_76" edges="g3_4_g4_4 g4_4_g5_4"/>
    <route id="ego_random_77" edges="tn_in_g3_4 g3_4_g2_4"/>
    <route id="ego_random_78" edges="g2_4_g3_4 g3_4_tn_in"/>
    <route id="ego_random_79" edges="g3_4_g4_4 g4_4_g5_4"/>
    <route id="ego_random_80" edges="g5_4_g4_4 g4_4_g3_4"/>
    <route id="ego_random_81" edges="ts_in_g3_0 g3_0_g3_1"/>
    <route id="ego_random_82" edges="g5_3_g5_2 g5_2_g4_2"/>
    <route id="ego_random_83" edges="te_in_g6_2 g6_2_g6_3"/>
    <route id="ego_random_84" edges="g6_2_g5_2 g5_2_g5_3"/>
    <route id="ego_random_85" edges="g3_4_g4_4 g4_4_g5_4"/>
    <route id="ego_random_86" edges="g6_1_g6_2 g6_2_te_in"/>
    <route id="ego_random_87" edges="g6_1_g6_2 g6_2_te_in"/>
    <route id="ego_random_88" edges="g1_2_g0_2 g0_2_tw_in"/>
    <route id="ego_random_89" edges="g0_3_g0_2 g0_2_tw_in"/>
    <route id="ego_random_90" edges="g6_3_g6_2 g6_2_g5_2"/>
    <route id="ego_random_91" edges="g6_3_g6_2 g6_2_g5_2"/>
    <route id="ego_random_92" edges="ts_in_g3_0 g3_0_g4_0"/>
    <route id="ego_random_93" edges="g3_4_g4_4 g4_4_g5_4"/>
    <route id="ego_random_94" edges="g5_3_g5_2 g5_2_g4_2"/>
    <route id="ego_random_95" edges="g5_3_g5_2 g5_2_g4_2"/>
    <route id="ego_random_96" edges="g5_2_g6_2 g6_2_te_in"/>
    <route id="ego_random_97" edges="tn_in_g3_4 g3_4_g3_3"/>
    <route id="ego_random_98" edges="g1_2_g0_2 g0_2_g0_3"/>
    <route id="ego_random_99" edges="g4_4_g3_4 g3_4_tn_in"/>
</routes>
