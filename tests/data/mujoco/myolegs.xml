<mujoco model="myolegs_attach">
  <compiler angle="radian"/>

  <default>
    <default class="myolegs">
      <joint armature="0.01" damping="0.5" limited="true"/>
      <geom contype="0" conaffinity="0" margin="0.001" rgba="0.8 0.8 0.8 1" material="myolegs_mat"/>
      <site size="0.001 0.005 0.005" group="3"/>
      <default class="myolegs_muscle">

        <tendon width="0.005" rgba="0.95 0.3 0.3 1"/>
        <general ctrlrange="0 1" ctrllimited="true" dyntype="muscle" dynprm="0.01 0.04" gaintype="muscle" biastype="muscle" gainprm="0.75 1.05 -1 400 0.5 1.6 1.5 1.3 1.2" biasprm="0.75 1.05 -1 400 0.5 1.6 1.5 1.3 1.2"/>
      </default>
      <default class="myolegs_wrap">
        <geom type="cylinder" group="3" rgba="0.5 0.5 0.9 0.5" mass="0"/>
      </default>
      <default class="myolegs_coll">
        <geom type="capsule" contype="1" group="4" rgba="0.8 0.7 0.5 0.1" mass="0" material="myolegs_matskin"/>
      </default>
      <default class="myolegs_touch">
        <site type="box" rgba="0.8 0.2 0.2 0.4"/>
      </default>
      <default class="myolegs_marker">
        <site size="0.02 0.005 0.005" group="4" rgba="0.8 0.8 0.2 1"/>
      </default>
    </default>
  </default>

  <asset>
    <texture type="cube" colorspace="auto" name="myolegs_tex" builtin="flat" mark="cross" rgb1="1 1 1" rgb2="1 1 1" markrgb="1 0.9 0.9" width="127" height="762"/>
    <material name="myolegs_mat" texture="myolegs_tex" texuniform="true"/>
    <material name="myolegs_matskin" specular="0.2" shininess="0.1" reflectance="0.5" rgba="0.8 0.7 0.5 0.1"/>
    <mesh name="r_pelvis" content_type="model/stl" file="meshes/r_pelvis.stl"/>
    <mesh name="l_pelvis" content_type="model/stl" file="meshes/l_pelvis.stl"/>
    <mesh name="r_femur" content_type="model/stl" file="meshes/r_femur.stl"/>
    <mesh name="r_tibia" content_type="model/stl" file="meshes/r_tibia.stl"/>
    <mesh name="r_fibula" content_type="model/stl" file="meshes/r_fibula.stl"/>
    <mesh name="r_talus" content_type="model/stl" file="meshes/r_talus.stl"/>
    <mesh name="r_foot" content_type="model/stl" file="meshes/r_foot.stl"/>
    <mesh name="r_bofoot" content_type="model/stl" file="meshes/r_bofoot.stl"/>
    <mesh name="r_patella" content_type="model/stl" file="meshes/r_patella.stl"/>
    <mesh name="l_femur" content_type="model/stl" file="meshes/l_femur.stl"/>
    <mesh name="l_tibia" content_type="model/stl" file="meshes/l_tibia.stl"/>
    <mesh name="l_fibula" content_type="model/stl" file="meshes/l_fibula.stl"/>
    <mesh name="l_talus" content_type="model/stl" file="meshes/l_talus.stl"/>
    <mesh name="l_foot" content_type="model/stl" file="meshes/l_foot.stl"/>
    <mesh name="l_bofoot" content_type="model/stl" file="meshes/l_bofoot.stl"/>
    <mesh name="l_patella" content_type="model/stl" file="meshes/l_patella.stl"/>
  </asset>

  <worldbody>
    <body name="myolegs_root">
      <site name="legs_root_attach" size="0.01"/>
      <body name="pelvis" childclass="myolegs" quat="0.500398 0.5 -0.5 -0.499602">
        <inertial pos="-0.07 -0.03 0" mass="10.96" diaginertia="0.0622075 0.0532711 0.0299242"/>
        <geom name="pelvis_col_r" class="myolegs_coll" size="0.11 0.13 0.11" pos="-0.08 -0.03 0.07" quat="0.995004 0.0998334 0 0" type="ellipsoid"/>
        <geom name="pelvis_col_l" class="myolegs_coll" size="0.11 0.13 0.11" pos="-0.08 -0.03 -0.07" quat="0.995004 -0.0998334 0 0" type="ellipsoid"/>
        <geom name="pelvis_r" pos="4.30211e-16 2.04697e-16 -4.16334e-16" quat="1 0 0 0" type="mesh" mesh="r_pelvis"/>
        <geom name="pelvis_l" pos="4.02456e-16 1.9082e-16 3.88578e-16" quat="1 0 0 0" type="mesh" mesh="l_pelvis"/>
        <geom name="Gmax1_at_pelvis_wrap_r" class="myolegs_wrap" size="0.04 0.075" pos="-0.077 -0.099 0.061" quat="0.931256 -0.288071 0.213142 -0.0659324"/>
        <geom name="Gmax2_at_pelvis_wrap_r" class="myolegs_wrap" size="0.04 0.05" pos="-0.08 -0.083 0.068" quat="0.912872 -0.359331 0.180301 -0.0709714"/>
        <geom name="Gmax3_at_pelvis_wrap_r" class="myolegs_wrap" size="0.04 0.05" pos="-0.083 -0.088 0.068" quat="0.99875 -0.0499792 0 0"/>
        <geom name="Gmax1_at_pelvis_wrap_l" class="myolegs_wrap" size="0.04 0.075" pos="-0.077 -0.099 -0.061" quat="0.931256 0.288071 -0.213142 -0.0659324"/>
        <geom name="Gmax2_at_pelvis_wrap_l" class="myolegs_wrap" size="0.04 0.05" pos="-0.08 -0.083 -0.068" quat="0.912872 0.359331 -0.180301 -0.0709714"/>
        <geom name="Gmax3_at_pelvis_wrap_l" class="myolegs_wrap" size="0.04 0.05" pos="-0.083 -0.088 -0.068" quat="0.99875 0.0499792 0 0"/>
        <geom name="PS_at_brim_wrap_r" class="myolegs_wrap" size="0.05" pos="-0.074 -0.06 0.0656" quat="0.981103 -0.13006 -0.127199 0.0658971" type="sphere"/>
        <geom name="PS_at_brim_wrap_l" class="myolegs_wrap" size="0.05" pos="-0.074 -0.06 -0.0656" quat="0.981103 0.13006 0.127199 0.0658971" type="sphere"/>
        <geom name="IL_at_brim_wrap_r" class="myolegs_wrap" size="0.0549" pos="-0.071 -0.065 0.0756" quat="0.874257 -0.193832 -0.0376181 0.443495" type="sphere"/>
        <geom name="IL_at_brim_wrap_l" class="myolegs_wrap" size="0.0549" pos="-0.071 -0.065 -0.0756" quat="0.874257 0.193832 0.0376181 0.443495" type="sphere"/>
        <site name="pelvis" class="myolegs_marker"/>
        <site name="addbrev-P1_r" pos="-0.0191 -0.094 0.0154"/>
        <site name="addlong-P1_r" pos="-0.0076 -0.0889 0.0189"/>
        <site name="addmagDist-P1_r" pos="-0.074 -0.1277 0.0398"/>
        <site name="addmagIsch-P1_r" pos="-0.0896 -0.1298 0.0417"/>
        <site name="addmagMid-P1_r" pos="-0.0527 -0.1208 0.0285"/>
        <site name="addmagProx-P1_r" pos="-0.031 -0.1076 0.0136"/>
        <site name="bflh-P1_r" pos="-0.104 -0.1191 0.0586"/>
        <site name="glmax1-P1_r" pos="-0.1231 0.0345 0.0563"/>
        <site name="glmax1-P2_r" pos="-0.1257 -0.0242 0.0779"/>
        <site name="glmax2-P1_r" pos="-0.1317 0.0087 0.0462"/>
        <site name="glmax2-P2_r" pos="-0.1344 -0.0609 0.0813"/>
        <site name="glmax3-P1_r" pos="-0.13 -0.0525 0.009"/>
        <site name="glmax3-P2_r" pos="-0.1273 -0.1263 0.0435"/>
        <site name="glmed1-P1_r" pos="-0.0445 0.0245 0.1172"/>
        <site name="glmed2-P1_r" pos="-0.085 0.0316 0.0675"/>
        <site name="glmed3-P1_r" pos="-0.1152 -0.0073 0.0526"/>
        <site name="glmin1-P1_r" pos="-0.0464 -0.0149 0.1042"/>
        <site name="glmin2-P1_r" pos="-0.0616 -0.0142 0.0971"/>
        <site name="glmin3-P1_r" pos="-0.0789 -0.0155 0.0798"/>
        <site name="grac-P1_r" pos="-0.0474 -0.1293 0.0246"/>
        <site name="iliacus-P1_r" pos="-0.0605 0.0309 0.0843"/>
        <site name="iliacus-P2_r" pos="-0.0135 -0.0557 0.0756"/>
        <site name="piri-P1_r" pos="-0.1018 -0.0065 0.0135"/>
        <site name="piri-P2_r" pos="-0.102 -0.0307 0.0609"/>
        <site name="psoas-P1_r" pos="-0.0606 0.062 0.039"/>
        <site name="psoas-P2_r" pos="-0.0205 -0.0654 0.0656"/>
        <site name="recfem-P1_r" pos="-0.024 -0.0388 0.0933"/>
        <site name="sart-P1_r" pos="-0.0195 -0.0156 0.1056"/>
        <site name="semimem-P1_r" pos="-0.0987 -0.114 0.0614"/>
        <site name="semiten-P1_r" pos="-0.1038 -0.1253 0.0515"/>
        <site name="tfl-P1_r" pos="-0.0311 0.0214 0.1241"/>
        <site name="addbrev-P1_l" pos="-0.0191 -0.094 -0.0154"/>
        <site name="addlong-P1_l" pos="-0.0076 -0.0889 -0.0189"/>
        <site name="addmagDist-P1_l" pos="-0.074 -0.1277 -0.0398"/>
        <site name="addmagIsch-P1_l" pos="-0.0896 -0.1298 -0.0417"/>
        <site name="addmagMid-P1_l" pos="-0.0527 -0.1208 -0.0285"/>
        <site name="addmagProx-P1_l" pos="-0.031 -0.1076 -0.0136"/>
        <site name="bflh-P1_l" pos="-0.104 -0.1191 -0.0586"/>
        <site name="glmax1-P1_l" pos="-0.1231 0.0345 -0.0563"/>
        <site name="glmax1-P2_l" pos="-0.1257 -0.0242 -0.0779"/>
        <site name="glmax2-P1_l" pos="-0.1317 0.0087 -0.0462"/>
        <site name="glmax2-P2_l" pos="-0.1344 -0.0609 -0.0813"/>
        <site name="glmax3-P1_l" pos="-0.13 -0.0525 -0.009"/>
        <site name="glmax3-P2_l" pos="-0.1273 -0.1263 -0.0435"/>
        <site name="glmed1-P1_l" pos="-0.0445 0.0245 -0.1172"/>
        <site name="glmed2-P1_l" pos="-0.085 0.0316 -0.0675"/>
        <site name="glmed3-P1_l" pos="-0.1152 -0.0073 -0.0526"/>
        <site name="glmin1-P1_l" pos="-0.0464 -0.0149 -0.1042"/>
        <site name="glmin2-P1_l" pos="-0.0616 -0.0142 -0.0971"/>
        <site name="glmin3-P1_l" pos="-0.0789 -0.0155 -0.0798"/>
        <site name="grac-P1_l" pos="-0.0474 -0.1293 -0.0246"/>
        <site name="iliacus-P1_l" pos="-0.0605 0.0309 -0.0843"/>
        <site name="iliacus-P2_l" pos="-0.0135 -0.0557 -0.0756"/>
        <site name="piri-P1_l" pos="-0.1018 -0.0065 -0.0135"/>
        <site name="piri-P2_l" pos="-0.102 -0.0307 -0.0609"/>
        <site name="psoas-P1_l" pos="-0.0606 0.062 -0.039"/>
        <site name="psoas-P2_l" pos="-0.0205 -0.0654 -0.0656"/>
        <site name="recfem-P1_l" pos="-0.024 -0.0388 -0.0933"/>
        <site name="sart-P1_l" pos="-0.0195 -0.0156 -0.1056"/>
        <site name="semimem-P1_l" pos="-0.0987 -0.114 -0.0614"/>
        <site name="semiten-P1_l" pos="-0.1038 -0.1253 -0.0515"/>
        <site name="tfl-P1_l" pos="-0.0311 0.0214 -0.1241"/>
        <site name="ASI_r" pos="0.0095 0.0181 0.1285"/>
        <site name="ASI_l" pos="0.0095 0.0181 -0.1285"/>
        <site name="PSI_r" pos="-0.155 0.035 0.045"/>
        <site name="PSI_l" pos="-0.155 0.035 -0.045"/>
        <site name="Gmax1_at_pelvis_site_glmax1_r" pos="-0.0929654 -0.0868446 0.124923"/>
        <site name="Gmax2_at_pelvis_site_glmax2_r" pos="-0.13018 -0.123216 0.121918"/>
        <site name="Gmax3_at_pelvis_site_glmax3_r" pos="-0.0530013 -0.127251 0.0521302"/>
        <site name="Gmax1_at_pelvis_site_glmax1_l" pos="-0.0929654 -0.0868446 -0.124923"/>
        <site name="Gmax2_at_pelvis_site_glmax2_l" pos="-0.13018 -0.123216 -0.121918"/>
        <site name="Gmax3_at_pelvis_site_glmax3_l" pos="-0.0530013 -0.127251 -0.0521302"/>
        <site name="PS_at_brim_site_psoas_r" pos="-0.0209166 -0.0856869 0.0790765"/>
        <site name="PS_at_brim_site_psoas_l" pos="-0.0209166 -0.0856869 -0.0790765"/>
        <site name="IL_at_brim_site_iliacus_r" pos="-0.0252603 -0.0256276 0.0928915"/>
        <site name="IL_at_brim_site_iliacus_l" pos="-0.0252603 -0.0256276 -0.0928915"/>
        <body name="femur_r" pos="-0.056276 -0.07849 0.07726">
          <inertial pos="0 -0.195 -0.0005" quat="0.708013 -0.7062 0 0" mass="8.4" diaginertia="0.1694 0.1694 0.0245269"/>
          <joint name="hip_flexion_r" range="-0.523599 2.0944"/>
          <joint name="hip_adduction_r" range="-0.872665 0.523599" axis="1 0 0"/>
          <joint name="hip_rotation_r" range="-0.698132 0.698132" axis="0 1 0"/>
          <geom name="femur1_col_r" class="myolegs_coll" size="0.08 0.100031" pos="0 -0.1 0.0175" quat="0.715888 -0.698215 0 0"/>
          <geom name="femur2_col_r" class="myolegs_coll" size="0.067 0.0951315" pos="0 -0.295 0.01" quat="0.725451 -0.688274 0 0"/>
          <geom name="femur_r" pos="-1.73472e-18 3.60822e-16 -2.08167e-17" quat="1 0 0 0" type="mesh" mesh="r_femur"/>
          <geom name="Gastroc_at_condyles_wrap_r" class="myolegs_wrap" size="0.025 0.05" pos="0.005 -0.41 0"/>
          <geom name="KnExt_at_fem_wrap_r" class="myolegs_wrap" size="0.025 0.05" pos="0.00358828 -0.402732 0.00209111" quat="0.999192 -0.0311532 0.025365 -0.00079084"/>
          <geom name="AB_at_femshaft_wrap_r" class="myolegs_wrap" size="0.0165 0.035" pos="0.0146434 -0.112595 0.023365" quat="0.671362 0.735248 0.0628354 0.0688147"/>
          <geom name="AL_at_femshaft_wrap_r" class="myolegs_wrap" size="0.0201 0.05" pos="0.0307327 -0.231909 0.0151137" quat="0.629067 0.774355 0.0429971 0.0529276"/>
          <geom name="AMprox_at_femshaft_wrap_r" class="myolegs_wrap" size="0.0211 0.035" pos="0.00518299 -0.0728948 0.025403" quat="0.689646 0.718132 0.0645174 0.0671823"/>
          <geom name="AMmid_at_femshaft_wrap_r" class="myolegs_wrap" size="0.0214 0.06" pos="0.0230125 -0.160711 0.0205842" quat="0.690996 0.719631 0.0472547 0.0492129"/>
          <geom name="AMdist_at_femshaft_wrap_r" class="myolegs_wrap" size="0.0218 0.1" pos="0.0316065 -0.260736 0.0093646" quat="0.652657 0.751902 0.061082 0.0703703"/>
          <geom name="AMisch_at_condyles_wrap_r" class="myolegs_wrap" size="0.04 0.12" pos="-0.0226511 -0.376831 -0.00315437" quat="0.638263 0.734777 -0.150578 -0.173347"/>
          <geom name="PECT_at_femshaft_wrap_r" class="myolegs_wrap" size="0.015 0.025" pos="0.00608573 -0.0845029 0.0304405" quat="0.610649 0.779832 0.0849157 0.108442"/>
          <site name="hip_r" class="myolegs_marker"/>
          <site name="addbrev-P2_r" pos="-0.002 -0.118 0.0249"/>
          <site name="addlong-P2_r" pos="0.0113 -0.2394 0.0158"/>
          <site name="addmagDist-P2_r" pos="0.0112 -0.2625 0.0193"/>
          <site name="addmagIsch-P2_r" pos="0.0048 -0.388 -0.0327"/>
          <site name="addmagMid-P2_r" pos="0.0024 -0.1624 0.0292"/>
          <site name="addmagProx-P2_r" pos="-0.0153 -0.0789 0.032"/>
          <site name="bfsh-P1_r" pos="0.005 -0.2111 0.0234"/>
          <site name="gaslat-P1_r" pos="-0.003 -0.3814 0.0277"/>
          <site name="gasmed-P1_r" pos="0.008 -0.3788 -0.0208"/>
          <site name="glmax1-P3_r" pos="-0.0444 -0.0326 0.0302"/>
          <site name="glmax1-P4_r" pos="-0.0277 -0.0566 0.047"/>
          <site name="glmax2-P3_r" pos="-0.045 -0.0584 0.0252"/>
          <site name="glmax2-P4_r" pos="-0.0156 -0.1016 0.0419"/>
          <site name="glmax3-P3_r" pos="-0.0281 -0.1125 0.0094"/>
          <site name="glmax3-P4_r" pos="-0.006 -0.1419 0.0411"/>
          <site name="glmed1-P2_r" pos="-0.0218 -0.0117 0.0555"/>
          <site name="glmed2-P2_r" pos="-0.0258 -0.0058 0.0527"/>
          <site name="glmed3-P2_r" pos="-0.0309 -0.0047 0.0518"/>
          <site name="glmin1-P2_r" pos="-0.0072 -0.0104 0.056"/>
          <site name="glmin2-P2_r" pos="-0.0096 -0.0104 0.056"/>
          <site name="glmin3-P2_r" pos="-0.0135 -0.0083 0.055"/>
          <site name="iliacus-P3_r" pos="-0.0023 -0.0565 0.0139"/>
          <site name="iliacus-P4_r" pos="-0.0122 -0.0637 0.0196"/>
          <site name="piri-P3_r" pos="-0.0148 -0.0036 0.0437"/>
          <site name="psoas-P3_r" pos="-0.0132 -0.0467 0.0046"/>
          <site name="psoas-P4_r" pos="-0.0235 -0.0524 0.0088"/>
          <site name="sart-P2_r" pos="-0.003 -0.3568 -0.0421"/>
          <site name="tfl-P2_r" pos="0.0294 -0.0995 0.0597"/>
          <site name="tfl-P3_r" pos="0.0107 -0.405 0.0324"/>
          <site name="vasint-P1_r" pos="0.029 -0.1924 0.031"/>
          <site name="vasint-P2_r" pos="0.0335 -0.2084 0.0285"/>
          <site name="vaslat-P1_r" pos="0.0048 -0.1854 0.0349"/>
          <site name="vaslat-P2_r" pos="0.0269 -0.2591 0.0409"/>
          <site name="vasmed-P1_r" pos="0.014 -0.2099 0.0188"/>
          <site name="vasmed-P2_r" pos="0.0356 -0.2769 0.0009"/>
          <site name="HJC_r"/>
          <site name="TH1_r" pos="0.018 -0.15 0.064"/>
          <site name="TH2_r" pos="0.08 -0.23 0.0047"/>
          <site name="TH3_r" pos="0.01 -0.3 0.06"/>
          <site name="LFC_r" pos="0 -0.404 0.05"/>
          <site name="MFC_r" pos="0 -0.404 -0.05"/>
          <site name="KnExt_at_fem_site_recfem_r" pos="0.028412 -0.418795 -0.0326861"/>
          <site name="KnExt_at_fem_site_vasint_r" pos="0.0140493 -0.375075 -0.00469312"/>
          <site name="KnExt_at_fem_site_vaslat_r" pos="0.0164816 -0.378983 -0.0366504"/>
          <site name="KnExt_at_fem_site_vasmed_r" pos="0.0179815 -0.374402 0.023524"/>
          <site name="AB_at_femshaft_site_addbrev_r" pos="-0.00249969 -0.126567 0.0261656"/>
          <site name="AL_at_femshaft_site_addlong_r" pos="0.0113183 -0.263228 0.00405212"/>
          <site name="AMprox_at_femshaft_site_addmagProx_r" pos="-0.0232677 -0.056978 0.0222299"/>
          <site name="AMmid_at_femshaft_site_addmagMid_r" pos="-0.0100694 -0.108641 0.0230602"/>
          <site name="AMdist_at_femshaft_site_addmagDist_r" pos="0.0146959 -0.298529 0.0158276"/>
          <site name="AMisch_at_condyles_site_addmagIsch_r" pos="-0.0360341 -0.49032 -0.0446456"/>
          <body name="tibia_r" pos="-4.6e-07 -0.404425 -0.00126526">
            <inertial pos="-0.005 -0.175 0.0025" quat="0.70204 -0.711847 0.0203385 0" mass="3.8" diaginertia="0.0771589 0.0771589 0.00690387"/>
            <joint name="knee_angle_translation2_r" type="slide" range="7.69254e-11 0.006792" axis="0.992246 0.123982 -0.00878916"/>
            <joint name="knee_angle_translation1_r" type="slide" range="9.53733e-08 0.00159883" axis="-0.124293 0.989762 -0.0701648"/>
            <joint name="knee_angle_r" range="0 2.0944" axis="-3.98373e-10 -0.0707131 -0.997497"/>
            <joint name="knee_angle_rotation2_r" range="-0.00167821 0.0335354" axis="0.992246 0.123982 -0.00878916"/>
            <joint name="knee_angle_rotation3_r" range="-0.262788 0.262788" axis="-0.124293 0.989762 -0.0701648"/>
            <geom name="tibia1_col_r" class="myolegs_coll" size="0.056 0.0701895" pos="-0.005 -0.07 0.00125" quat="0.700782 -0.711563 0.0508259 0"/>
            <geom name="tibia2_col_r" class="myolegs_coll" size="0.048 0.105007" pos="-0.01 -0.245 0.00375" quat="0.702886 -0.711303 0 0"/>
            <geom name="tibia_r" pos="3.68629e-18 3.60822e-16 -6.50521e-18" quat="1 0 0 0" type="mesh" mesh="r_tibia"/>
            <geom name="fibula_r" pos="6.93889e-17 8.04912e-16 -7.97973e-17" quat="1 0 0 0" type="mesh" mesh="r_fibula"/>
            <geom name="GasLat_at_shank_wrap_r" class="myolegs_wrap" size="0.055 0.05" pos="-0.0074 -0.074 -0.0033" quat="-0.0298211 0.737282 0.655511 -0.160722"/>
            <geom name="GasMed_at_shank_wrap_r" class="myolegs_wrap" size="0.055 0.05" pos="-0.0074 -0.074 -0.0033" quat="0.073733 0.735403 0.67187 -0.048347"/>
            <geom name="GR_at_condyles_wrap_r" class="myolegs_wrap" size="0.036 0.05" pos="-0.003 -0.02 0" quat="0.980067 0 -0.198669 0"/>
            <geom name="SM_at_condyles_wrap_r" class="myolegs_wrap" size="0.0352 0.05" pos="-0.001 -0.02 0" quat="0.99875 0 -0.0499792 0"/>
            <geom name="ST_at_condyles_wrap_r" class="myolegs_wrap" size="0.0425 0.05" pos="-0.002 -0.0205 0" quat="0.995004 0 -0.0998334 0"/>
            <geom name="BF_at_gastroc_wrap_r" class="myolegs_wrap" size="0.03 0.075" pos="-0.058 -0.06 0"/>
            <site name="knee_r" class="myolegs_marker"/>
            <site name="bflh-P2_r" pos="-0.0337 -0.035 0.0253"/>
            <site name="bflh-P3_r" pos="-0.0287 -0.0455 0.0303"/>
            <site name="bfsh-P2_r" pos="-0.0301 -0.0419 0.0318"/>
            <site name="edl-P1_r" pos="-0.016 -0.1157 0.0205"/>
            <site name="edl-P2_r" pos="0.0164 -0.376 0.0112"/>
            <site name="ehl-P1_r" pos="-0.014 -0.155 0.0189"/>
            <site name="ehl-P2_r" pos="0.0071 -0.2909 0.0164"/>
            <site name="ehl-P3_r" pos="0.02 -0.3693 -0.0028"/>
            <site name="fdl-P1_r" pos="-0.0023 -0.1832 -0.0018"/>
            <site name="fdl-P2_r" pos="-0.0176 -0.3645 -0.0124"/>
            <site name="fhl-P1_r" pos="-0.031 -0.2163 0.02"/>
            <site name="fhl-P2_r" pos="-0.0242 -0.3671 -0.0076"/>
            <site name="grac-P2_r" pos="-0.0184 -0.0476 -0.0296"/>
            <site name="grac-P3_r" pos="0.0018 -0.0696 -0.0157"/>
            <site name="perbrev-P1_r" pos="-0.0243 -0.2532 0.0251"/>
            <site name="perbrev-P2_r" pos="-0.0339 -0.3893 0.0249"/>
            <site name="perbrev-P3_r" pos="-0.0285 -0.4004 0.0255"/>
            <site name="perlong-P1_r" pos="-0.02 -0.1373 0.0282"/>
            <site name="perlong-P2_r" pos="-0.0317 -0.39 0.0237"/>
            <site name="perlong-P3_r" pos="-0.0272 -0.4014 0.024"/>
            <site name="recfem-P5_r" pos="0.0326 -0.0631 -0.0005"/>
            <site name="sart-P3_r" pos="-0.0251 -0.0401 -0.0365"/>
            <site name="sart-P4_r" pos="-0.0159 -0.0599 -0.0264"/>
            <site name="sart-P5_r" pos="0.0136 -0.081 -0.0026"/>
            <site name="semimem-P2_r" pos="-0.029 -0.0417 -0.0196"/>
            <site name="semiten-P2_r" pos="-0.0312 -0.0508 -0.0229"/>
            <site name="semiten-P3_r" pos="0.0019 -0.0773 -0.0117"/>
            <site name="soleus-P1_r" pos="-0.0076 -0.0916 0.0098"/>
            <site name="tfl-P4_r" pos="0.0108 -0.041 0.0346"/>
            <site name="tibant-P1_r" pos="0.0154 -0.1312 0.0162"/>
            <site name="tibant-P2_r" pos="0.0251 -0.1906 0.0128"/>
            <site name="tibant-P3_r" pos="0.0233 -0.3659 -0.0132"/>
            <site name="tibpost-P1_r" pos="-0.0041 -0.1304 0.0103"/>
            <site name="tibpost-P2_r" pos="-0.0164 -0.3655 -0.0175"/>
            <site name="vasint-P5_r" pos="0.0326 -0.0632 0.0004"/>
            <site name="vaslat-P5_r" pos="0.0325 -0.0634 0.0051"/>
            <site name="vasmed-P5_r" pos="0.0319 -0.0636 -0.0068"/>
            <site name="KJC_r" pos="0.0017 -0.0024 -0.0085"/>
            <site name="TB1_r" pos="-0.0017 -0.1565 0.0492"/>
            <site name="TB2_r" pos="0.037 -0.2301 -0.0039"/>
            <site name="TB3_r" pos="0.0114 -0.2952 0.0554"/>
            <site name="LMAL_r" pos="-0.005 -0.3888 0.053"/>
            <site name="MMAL_r" pos="0.006 -0.3888 -0.038"/>
            <site name="tibial_plateau_r" pos="-0.0081 -0.017 -0.0015"/>
            <site name="GasLat_at_shank_site_gaslat_r" pos="-0.0512647 -0.0235815 -0.0514609"/>
            <site name="GasMed_at_shank_site_gasmed_r" pos="-0.0226964 -0.1301 0.0498879"/>
            <site name="GR_at_condyles_site_grac_r" pos="-0.0513804 -0.042587 0.0198669"/>
            <site name="SM_at_condyles_site_semimem_r" pos="-0.0387876 -0.035171 -0.0182577"/>
            <site name="ST_at_condyles_site_semiten_r" pos="-0.0428471 -0.0468901 -0.0181631"/>
            <site name="BF_at_gastroc_site_bfsh_r" pos="-0.0687049 -0.0256284 0.0426731"/>
            <body name="talus_r" pos="-0.01 -0.4 0">
              <joint name="ankle_angle_r" range="-0.698132 0.523599" axis="-0.105014 -0.174022 0.979126"/>
              <geom name="talus_r" quat="1 0 0 0" type="mesh" mesh="r_talus"/>
              <site name="ankle_r" class="myolegs_marker"/>
              <site name="AJC_r"/>
              <body name="calcn_r" pos="-0.04877 -0.04195 0.00792">
                <inertial pos="0.0821377 0.0108024 -0.000944392" quat="0.502987 0.541341 0.493601 0.458598" mass="1.14" diaginertia="0.00313636 0.00297113 0.000941737"/>
                <joint name="subtalar_angle_r" range="-0.349066 0.349066" axis="0.78718 0.604747 -0.120949"/>
                <geom name="foot_r" pos="-5.13478e-16 -1.00614e-16 2.25514e-17" quat="1 0 0 0" type="mesh" mesh="r_foot"/>
                <geom name="foot_col1_r" class="myolegs_coll" size="0.02 0.0831039" pos="0.0925 0 -0.02" quat="0.6632 0 0.748442 0"/>
                <geom name="foot_col3_r" class="myolegs_coll" size="0.02 0.0657647" pos="0.075 0 0.02" quat="0.758965 0 0.651131 0"/>
                <geom name="foot_col4_r" class="myolegs_coll" size="0.085 0.035 0.04" pos="0.08 0.02 0" quat="0.995004 0 0 -0.0998334" type="ellipsoid"/>
                <site name="edl-P3_r" pos="0.0919 0.036 0.0008"/>
                <site name="edl-P4_r" pos="0.1616 0.0055 0.013"/>
                <site name="ehl-P4_r" pos="0.097 0.0389 -0.0211"/>
                <site name="ehl-P5_r" pos="0.1293 0.0309 -0.0257"/>
                <site name="ehl-P6_r" pos="0.1734 0.0139 -0.028"/>
                <site name="fdl-P3_r" pos="0.0436 0.0315 -0.028"/>
                <site name="fdl-P4_r" pos="0.0708 0.0176 -0.0263"/>
                <site name="fdl-P5_r" pos="0.1658 -0.0081 0.0116"/>
                <site name="fhl-P3_r" pos="0.0374 0.0276 -0.0241"/>
                <site name="fhl-P4_r" pos="0.1038 0.0068 -0.0256"/>
                <site name="fhl-P5_r" pos="0.1726 -0.0053 -0.0269"/>
                <site name="gaslat-P2_r" pos="0.0044 0.031 -0.0053"/>
                <site name="gasmed-P2_r" pos="0.0044 0.031 -0.0053"/>
                <site name="perbrev-P4_r" pos="0.0471 0.027 0.0233"/>
                <site name="perbrev-P5_r" pos="0.0677 0.0219 0.0343"/>
                <site name="perlong-P4_r" pos="0.0438 0.023 0.0221"/>
                <site name="perlong-P5_r" pos="0.0681 0.0106 0.0284"/>
                <site name="perlong-P6_r" pos="0.0852 0.0069 0.0118"/>
                <site name="perlong-P7_r" pos="0.1203 0.0085 -0.0184"/>
                <site name="soleus-P2_r" pos="0.0044 0.031 -0.0053"/>
                <site name="tibant-P4_r" pos="0.1166 0.0178 -0.0305"/>
                <site name="tibpost-P3_r" pos="0.0417 0.0334 -0.0286"/>
                <site name="tibpost-P4_r" pos="0.0772 0.0159 -0.0281"/>
                <site name="CAL_r" pos="-0.025 0.02 -0.005"/>
                <site name="TOE_r" pos="0.205 0.0297 -0.03"/>
                <site name="MT5_r" pos="0.145 0.0249 0.059"/>
                <site name="foot_touch_r" class="myolegs_touch" size="0.1 0.01 0.055" pos="0.09 -0.01 0"/>
                <body name="toes_r" pos="0.1788 -0.002 0.00108">
                  <joint name="mtp_angle_r" range="-0.523599 0.523599" axis="0.580954 0 -0.813936"/>
                  <geom name="bofoot_col1_r" class="myolegs_coll" size="0.0175 0.045" pos="0.04 0 0.01" quat="0.400864 0 0.916138 0"/>
                  <geom name="bofoot_col2_r" class="myolegs_coll" size="0.02 0.04" pos="0.01 0 0" quat="0.305011 0 0.952349 0"/>
                  <geom name="bofoot_r" quat="1 0 0 0" type="mesh" mesh="r_bofoot"/>
                  <site name="toe_r" class="myolegs_marker"/>
                  <site name="toes_touch_r" class="myolegs_touch" size="0.04 0.01 0.0675" pos="0.0275 -0.01 0" quat="0.939373 0 -0.342898 0"/>
                  <site name="edl-P5_r" pos="0.0003 0.0047 0.0153"/>
                  <site name="edl-P6_r" pos="0.0443 -0.0004 0.025"/>
                  <site name="ehl-P7_r" pos="0.0298 0.0041 -0.0245"/>
                  <site name="ehl-P8_r" pos="0.0563 0.0034 -0.0186"/>
                  <site name="fdl-P6_r" pos="-0.0019 -0.0078 0.0147"/>
                  <site name="fdl-P7_r" pos="0.0285 -0.0071 0.0215"/>
                  <site name="fdl-P8_r" pos="0.0441 -0.006 0.0242"/>
                  <site name="fhl-P6_r" pos="0.0155 -0.0064 -0.0265"/>
                  <site name="fhl-P7_r" pos="0.0562 -0.0102 -0.0181"/>
                </body>
              </body>
            </body>
          </body>
          <body name="patella_r" pos="-0.00809 -0.40796 0">
            <joint name="knee_angle_beta_translation2_r" type="slide" range="-0.0408267 -0.0108281" axis="0 1 0"/>
            <joint name="knee_angle_beta_translation1_r" type="slide" range="-0.0227731 0.0524192" axis="1 0 0"/>
            <joint name="knee_angle_beta_rotation1_r" range="-1.79241 0.010506"/>
            <geom name="patella_r" quat="1 0 0 0" type="mesh" mesh="r_patella"/>
            <site name="recfem-P2_r" pos="0.01 0.049 0.0007"/>
            <site name="recfem-P3_r" pos="0.0121 0.0437 -0.001"/>
            <site name="recfem-P4_r" pos="0.005 0.0025 0"/>
            <site name="vasint-P3_r" pos="0.0058 0.048 -0.0006"/>
            <site name="vasint-P4_r" pos="0.005 0.0025 -0.0004"/>
            <site name="vaslat-P3_r" pos="0.0103 0.0423 0.0141"/>
            <site name="vaslat-P4_r" pos="0.005 0.0025 0.0073"/>
            <site name="vasmed-P3_r" pos="0.0063 0.0445 -0.017"/>
            <site name="vasmed-P4_r" pos="0.005 0.0025 -0.0085"/>
          </body>
        </body>
        <body name="femur_l" pos="-0.056276 -0.07849 -0.07726">
          <inertial pos="0 -0.195 0.0005" quat="0.7062 -0.708013 0 0" mass="8.4" diaginertia="0.1694 0.1694 0.0245269"/>
          <joint name="hip_flexion_l" range="-0.523599 2.0944"/>
          <joint name="hip_adduction_l" range="-0.872665 0.523599" axis="-1 0 0"/>
          <joint name="hip_rotation_l" range="-0.698132 0.698132" axis="0 -1 0"/>
          <geom name="femur1_col_l" class="myolegs_coll" size="0.08 0.100031" pos="0 -0.1 -0.0175" quat="0.698215 -0.715888 0 0"/>
          <geom name="femur2_col_l" class="myolegs_coll" size="0.067 0.0951315" pos="0 -0.295 -0.01" quat="0.688274 -0.725451 0 0"/>
          <geom name="femur_l" pos="-1.40946e-18 3.60822e-16 2.08167e-17" quat="1 0 0 0" type="mesh" mesh="l_femur"/>
          <geom name="Gastroc_at_condyles_wrap_l" class="myolegs_wrap" size="0.025 0.05" pos="0.005 -0.41 0"/>
          <geom name="KnExt_at_fem_wrap_l" class="myolegs_wrap" size="0.025 0.05" pos="0.00358828 -0.402732 -0.00209111" quat="0.999192 0.0311532 -0.025365 -0.00079084"/>
          <geom name="AB_at_femshaft_wrap_l" class="myolegs_wrap" size="0.0165 0.035" pos="0.0146434 -0.112595 -0.023365" quat="0.671362 -0.735248 -0.0628354 0.0688147"/>
          <geom name="AL_at_femshaft_wrap_l" class="myolegs_wrap" size="0.0201 0.05" pos="0.0307327 -0.231909 -0.0151137" quat="0.629067 -0.774355 -0.0429971 0.0529276"/>
          <geom name="AMprox_at_femshaft_wrap_l" class="myolegs_wrap" size="0.0211 0.035" pos="0.00518299 -0.0728948 -0.025403" quat="0.689646 -0.718132 -0.0645174 0.0671823"/>
          <geom name="AMmid_at_femshaft_wrap_l" class="myolegs_wrap" size="0.0214 0.06" pos="0.0230125 -0.160711 -0.0205842" quat="0.690996 -0.719631 -0.0472547 0.0492129"/>
          <geom name="AMdist_at_femshaft_wrap_l" class="myolegs_wrap" size="0.0218 0.1" pos="0.0316065 -0.260736 -0.0093646" quat="0.652657 -0.751902 -0.061082 0.0703703"/>
          <geom name="AMisch_at_condyles_wrap_l" class="myolegs_wrap" size="0.04 0.12" pos="-0.0226511 -0.376831 0.00315437" quat="0.638263 -0.734777 0.150578 -0.173347"/>
          <geom name="PECT_at_femshaft_wrap_l" class="myolegs_wrap" size="0.015 0.025" pos="0.00608573 -0.0845029 -0.0304405" quat="0.610649 -0.779832 -0.0849157 0.108442"/>
          <site name="hip_l" class="myolegs_marker"/>
          <site name="addbrev-P2_l" pos="-0.002 -0.118 -0.0249"/>
          <site name="addlong-P2_l" pos="0.0113 -0.2394 -0.0158"/>
          <site name="addmagDist-P2_l" pos="0.0112 -0.2625 -0.0193"/>
          <site name="addmagIsch-P2_l" pos="0.0048 -0.388 0.0327"/>
          <site name="addmagMid-P2_l" pos="0.0024 -0.1624 -0.0292"/>
          <site name="addmagProx-P2_l" pos="-0.0153 -0.0789 -0.032"/>
          <site name="bfsh-P1_l" pos="0.005 -0.2111 -0.0234"/>
          <site name="gaslat-P1_l" pos="-0.003 -0.3814 -0.0277"/>
          <site name="gasmed-P1_l" pos="0.008 -0.3788 0.0208"/>
          <site name="glmax1-P3_l" pos="-0.0444 -0.0326 -0.0302"/>
          <site name="glmax1-P4_l" pos="-0.0277 -0.0566 -0.047"/>
          <site name="glmax2-P3_l" pos="-0.045 -0.0584 -0.0252"/>
          <site name="glmax2-P4_l" pos="-0.0156 -0.1016 -0.0419"/>
          <site name="glmax3-P3_l" pos="-0.0281 -0.1125 -0.0094"/>
          <site name="glmax3-P4_l" pos="-0.006 -0.1419 -0.0411"/>
          <site name="glmed1-P2_l" pos="-0.0218 -0.0117 -0.0555"/>
          <site name="glmed2-P2_l" pos="-0.0258 -0.0058 -0.0527"/>
          <site name="glmed3-P2_l" pos="-0.0309 -0.0047 -0.0518"/>
          <site name="glmin1-P2_l" pos="-0.0072 -0.0104 -0.056"/>
          <site name="glmin2-P2_l" pos="-0.0096 -0.0104 -0.056"/>
          <site name="glmin3-P2_l" pos="-0.0135 -0.0083 -0.055"/>
          <site name="iliacus-P3_l" pos="-0.0023 -0.0565 -0.0139"/>
          <site name="iliacus-P4_l" pos="-0.0122 -0.0637 -0.0196"/>
          <site name="piri-P3_l" pos="-0.0148 -0.0036 -0.0437"/>
          <site name="psoas-P3_l" pos="-0.0132 -0.0467 -0.0046"/>
          <site name="psoas-P4_l" pos="-0.0235 -0.0524 -0.0088"/>
          <site name="sart-P2_l" pos="-0.003 -0.3568 0.0421"/>
          <site name="tfl-P2_l" pos="0.0294 -0.0995 -0.0597"/>
          <site name="tfl-P3_l" pos="0.0107 -0.405 -0.0324"/>
          <site name="vasint-P1_l" pos="0.029 -0.1924 -0.031"/>
          <site name="vasint-P2_l" pos="0.0335 -0.2084 -0.0285"/>
          <site name="vaslat-P1_l" pos="0.0048 -0.1854 -0.0349"/>
          <site name="vaslat-P2_l" pos="0.0269 -0.2591 -0.0409"/>
          <site name="vasmed-P1_l" pos="0.014 -0.2099 -0.0188"/>
          <site name="vasmed-P2_l" pos="0.0356 -0.2769 -0.0009"/>
          <site name="HJC_l"/>
          <site name="TH1_l" pos="0.018 -0.15 -0.064"/>
          <site name="TH2_l" pos="0.08 -0.23 -0.0047"/>
          <site name="TH3_l" pos="0.01 -0.3 -0.06"/>
          <site name="LFC_l" pos="0 -0.404 -0.05"/>
          <site name="MFC_l" pos="0 -0.404 0.05"/>
          <site name="KnExt_at_fem_site_recfem_l" pos="0.028412 -0.418795 0.0326861"/>
          <site name="KnExt_at_fem_site_vasint_l" pos="0.0140493 -0.375075 0.00469312"/>
          <site name="KnExt_at_fem_site_vaslat_l" pos="0.0164816 -0.378983 0.0366504"/>
          <site name="KnExt_at_fem_site_vasmed_l" pos="0.0179815 -0.374402 -0.023524"/>
          <site name="AB_at_femshaft_site_addbrev_l" pos="-0.00249969 -0.126567 -0.0261656"/>
          <site name="AL_at_femshaft_site_addlong_l" pos="0.0113183 -0.263228 -0.00405212"/>
          <site name="AMprox_at_femshaft_site_addmagProx_l" pos="-0.0232677 -0.056978 -0.0222299"/>
          <site name="AMmid_at_femshaft_site_addmagMid_l" pos="-0.0100694 -0.108641 -0.0230602"/>
          <site name="AMdist_at_femshaft_site_addmagDist_l" pos="0.0146959 -0.298529 -0.0158276"/>
          <site name="AMisch_at_condyles_site_addmagIsch_l" pos="-0.0360341 -0.49032 0.0446456"/>
          <body name="tibia_l" pos="-4.6e-07 -0.404425 0.00126526">
            <inertial pos="-0.005 -0.175 -0.0025" quat="0.712137 -0.701754 0.0200501 0" mass="3.8" diaginertia="0.0771589 0.0771589 0.00690387"/>
            <joint name="knee_angle_translation2_l" type="slide" range="7.69254e-11 0.006792" axis="0.992246 0.123982 0.00878916"/>
            <joint name="knee_angle_translation1_l" type="slide" range="9.53733e-08 0.00159883" axis="-0.124293 0.989762 0.0701648"/>
            <joint name="knee_angle_l" range="0 2.0944" axis="3.98373e-10 0.0707131 -0.997497"/>
            <joint name="knee_angle_rotation2_l" range="-0.00167821 0.0335354" axis="-0.992246 -0.123982 -0.00878916"/>
            <joint name="knee_angle_rotation3_l" range="-0.262788 0.262788" axis="0.124293 -0.989762 -0.0701648"/>
            <geom name="tibia1_col_l" class="myolegs_coll" size="0.056 0.0701895" pos="-0.005 -0.07 -0.00125" quat="0.713375 -0.699001 0.0499287 0"/>
            <geom name="tibia2_col_l" class="myolegs_coll" size="0.048 0.105007" pos="-0.01 -0.245 -0.00375" quat="0.711303 -0.702886 0 0"/>
            <geom name="tibia_l" pos="3.68629e-18 3.60822e-16 6.50521e-18" quat="1 0 0 0" type="mesh" mesh="l_tibia"/>
            <geom name="fibula_l" pos="6.93889e-17 8.04912e-16 7.97973e-17" quat="1 0 0 0" type="mesh" mesh="l_fibula"/>
            <geom name="GasLat_at_shank_wrap_l" class="myolegs_wrap" size="0.055 0.05" pos="-0.0074 -0.074 0.0033" quat="-0.0298211 -0.737282 -0.655511 -0.160722"/>
            <geom name="GasMed_at_shank_wrap_l" class="myolegs_wrap" size="0.055 0.05" pos="-0.0074 -0.074 0.0033" quat="0.073733 -0.735403 -0.67187 -0.048347"/>
            <geom name="GR_at_condyles_wrap_l" class="myolegs_wrap" size="0.036 0.05" pos="-0.003 -0.02 0" quat="0.980067 0 0.198669 0"/>
            <geom name="SM_at_condyles_wrap_l" class="myolegs_wrap" size="0.0352 0.05" pos="-0.001 -0.02 0" quat="0.99875 0 0.0499792 0"/>
            <geom name="ST_at_condyles_wrap_l" class="myolegs_wrap" size="0.0425 0.05" pos="-0.002 -0.0205 0" quat="0.995004 0 0.0998334 0"/>
            <geom name="BF_at_gastroc_wrap_l" class="myolegs_wrap" size="0.03 0.075" pos="-0.058 -0.06 0"/>
            <site name="knee_l" class="myolegs_marker"/>
            <site name="bflh-P2_l" pos="-0.0337 -0.035 -0.0253"/>
            <site name="bflh-P3_l" pos="-0.0287 -0.0455 -0.0303"/>
            <site name="bfsh-P2_l" pos="-0.0301 -0.0419 -0.0318"/>
            <site name="edl-P1_l" pos="-0.016 -0.1157 -0.0205"/>
            <site name="edl-P2_l" pos="0.0164 -0.376 -0.0112"/>
            <site name="ehl-P1_l" pos="-0.014 -0.155 -0.0189"/>
            <site name="ehl-P2_l" pos="0.0071 -0.2909 -0.0164"/>
            <site name="ehl-P3_l" pos="0.02 -0.3693 0.0028"/>
            <site name="fdl-P1_l" pos="-0.0023 -0.1832 0.0018"/>
            <site name="fdl-P2_l" pos="-0.0176 -0.3645 0.0124"/>
            <site name="fhl-P1_l" pos="-0.031 -0.2163 -0.02"/>
            <site name="fhl-P2_l" pos="-0.0242 -0.3671 0.0076"/>
            <site name="grac-P2_l" pos="-0.0184 -0.0476 0.0296"/>
            <site name="grac-P3_l" pos="0.0018 -0.0696 0.0157"/>
            <site name="perbrev-P1_l" pos="-0.0243 -0.2532 -0.0251"/>
            <site name="perbrev-P2_l" pos="-0.0339 -0.3893 -0.0249"/>
            <site name="perbrev-P3_l" pos="-0.0285 -0.4004 -0.0255"/>
            <site name="perlong-P1_l" pos="-0.02 -0.1373 -0.0282"/>
            <site name="perlong-P2_l" pos="-0.0317 -0.39 -0.0237"/>
            <site name="perlong-P3_l" pos="-0.0272 -0.4014 -0.024"/>
            <site name="recfem-P5_l" pos="0.0326 -0.0631 0.0005"/>
            <site name="sart-P3_l" pos="-0.0251 -0.0401 0.0365"/>
            <site name="sart-P4_l" pos="-0.0159 -0.0599 0.0264"/>
            <site name="sart-P5_l" pos="0.0136 -0.081 0.0026"/>
            <site name="semimem-P2_l" pos="-0.029 -0.0417 0.0196"/>
            <site name="semiten-P2_l" pos="-0.0312 -0.0508 0.0229"/>
            <site name="semiten-P3_l" pos="0.0019 -0.0773 0.0117"/>
            <site name="soleus-P1_l" pos="-0.0076 -0.0916 -0.0098"/>
            <site name="tfl-P4_l" pos="0.0108 -0.041 -0.0346"/>
            <site name="tibant-P1_l" pos="0.0154 -0.1312 -0.0162"/>
            <site name="tibant-P2_l" pos="0.0251 -0.1906 -0.0128"/>
            <site name="tibant-P3_l" pos="0.0233 -0.3659 0.0132"/>
            <site name="tibpost-P1_l" pos="-0.0041 -0.1304 -0.0103"/>
            <site name="tibpost-P2_l" pos="-0.0164 -0.3655 0.0175"/>
            <site name="vasint-P5_l" pos="0.0326 -0.0632 -0.0004"/>
            <site name="vaslat-P5_l" pos="0.0325 -0.0634 -0.0051"/>
            <site name="vasmed-P5_l" pos="0.0319 -0.0636 0.0068"/>
            <site name="KJC_l" pos="0.0017 -0.0024 0.0085"/>
            <site name="TB1_l" pos="-0.0017 -0.1565 -0.0492"/>
            <site name="TB2_l" pos="0.037 -0.2301 0.0039"/>
            <site name="TB3_l" pos="0.0114 -0.2952 -0.0554"/>
            <site name="LMAL_l" pos="-0.005 -0.3888 -0.053"/>
            <site name="MMAL_l" pos="0.006 -0.3888 0.038"/>
            <site name="tibial_plateau_l" pos="-0.0081 -0.017 0.0015"/>
            <site name="GasLat_at_shank_site_gaslat_l" pos="-0.0512647 -0.0235815 0.0514609"/>
            <site name="GasMed_at_shank_site_gasmed_l" pos="-0.0226964 -0.1301 -0.0498879"/>
            <site name="GR_at_condyles_site_grac_l" pos="-0.0513804 -0.042587 -0.0198669"/>
            <site name="SM_at_condyles_site_semimem_l" pos="-0.0387876 -0.035171 0.0182577"/>
            <site name="ST_at_condyles_site_semiten_l" pos="-0.0428471 -0.0468901 0.0181631"/>
            <site name="BF_at_gastroc_site_bfsh_l" pos="-0.0687049 -0.0256284 -0.0426731"/>
            <body name="talus_l" pos="-0.01 -0.4 0">
              <joint name="ankle_angle_l" range="-0.698132 0.523599" axis="0.105014 0.174022 0.979126"/>
              <geom name="talus_l" quat="1 0 0 0" type="mesh" mesh="l_talus"/>
              <site name="ankle_l" class="myolegs_marker"/>
              <site name="AJC_l"/>
              <body name="calcn_l" pos="-0.04877 -0.04195 -0.00792">
                <inertial pos="0.0821377 0.0108024 0.000944392" quat="0.541341 0.502987 0.458598 0.493601" mass="1.14" diaginertia="0.00313636 0.00297113 0.000941737"/>
                <joint name="subtalar_angle_l" range="-0.349066 0.349066" axis="-0.78718 -0.604747 -0.120949"/>
                <geom name="foot_l" pos="-4.85723e-16 -9.36751e-17 -2.08167e-17" quat="1 0 0 0" type="mesh" mesh="l_foot"/>
                <geom name="foot_col1_l" class="myolegs_coll" size="0.02 0.0831039" pos="0.0925 0 0.02" quat="0.748442 0 0.6632 0"/>
                <geom name="foot_col3_l" class="myolegs_coll" size="0.02 0.0657647" pos="0.075 0 -0.02" quat="0.651131 0 0.758965 0"/>
                <geom name="foot_col4_l" class="myolegs_coll" size="0.085 0.035 0.04" pos="0.08 0.02 0" quat="0.995004 0 0 -0.0998334" type="ellipsoid"/>
                <site name="edl-P3_l" pos="0.0919 0.036 -0.0008"/>
                <site name="edl-P4_l" pos="0.1616 0.0055 -0.013"/>
                <site name="ehl-P4_l" pos="0.097 0.0389 0.0211"/>
                <site name="ehl-P5_l" pos="0.1293 0.0309 0.0257"/>
                <site name="ehl-P6_l" pos="0.1734 0.0139 0.028"/>
                <site name="fdl-P3_l" pos="0.0436 0.0315 0.028"/>
                <site name="fdl-P4_l" pos="0.0708 0.0176 0.0263"/>
                <site name="fdl-P5_l" pos="0.1658 -0.0081 -0.0116"/>
                <site name="fhl-P3_l" pos="0.0374 0.0276 0.0241"/>
                <site name="fhl-P4_l" pos="0.1038 0.0068 0.0256"/>
                <site name="fhl-P5_l" pos="0.1726 -0.0053 0.0269"/>
                <site name="gaslat-P2_l" pos="0.0044 0.031 0.0053"/>
                <site name="gasmed-P2_l" pos="0.0044 0.031 0.0053"/>
                <site name="perbrev-P4_l" pos="0.0471 0.027 -0.0233"/>
                <site name="perbrev-P5_l" pos="0.0677 0.0219 -0.0343"/>
                <site name="perlong-P4_l" pos="0.0438 0.023 -0.0221"/>
                <site name="perlong-P5_l" pos="0.0681 0.0106 -0.0284"/>
                <site name="perlong-P6_l" pos="0.0852 0.0069 -0.0118"/>
                <site name="perlong-P7_l" pos="0.1203 0.0085 0.0184"/>
                <site name="soleus-P2_l" pos="0.0044 0.031 0.0053"/>
                <site name="tibant-P4_l" pos="0.1166 0.0178 0.0305"/>
                <site name="tibpost-P3_l" pos="0.0417 0.0334 0.0286"/>
                <site name="tibpost-P4_l" pos="0.0772 0.0159 0.0281"/>
                <site name="CAL_l" pos="-0.025 0.02 0.005"/>
                <site name="TOE_l" pos="0.205 0.0297 0.03"/>
                <site name="MT5_l" pos="0.145 0.0249 -0.059"/>
                <site name="foot_touch_l" class="myolegs_touch" size="0.1 0.01 0.055" pos="0.09 -0.01 0"/>
                <body name="toes_l" pos="0.1788 -0.002 -0.00108">
                  <joint name="mtp_angle_l" range="-0.523599 0.523599" axis="-0.580954 0 -0.813936"/>
                  <geom name="bofoot_col1_l" class="myolegs_coll" size="0.0175 0.045" pos="0.04 0 -0.01" quat="0.400864 0 -0.916138 0"/>
                  <geom name="bofoot_col2_l" class="myolegs_coll" size="0.02 0.04" pos="0.01 0 0" quat="0.305011 0 -0.952349 0"/>
                  <geom name="bofoot_l" quat="1 0 0 0" type="mesh" mesh="l_bofoot"/>
                  <site name="toe_l" class="myolegs_marker"/>
                  <site name="toes_touch_l" class="myolegs_touch" size="0.04 0.01 0.0675" pos="0.0275 -0.01 0" quat="0.939373 0 0.342898 0"/>
                  <site name="edl-P5_l" pos="0.0003 0.0047 -0.0153"/>
                  <site name="edl-P6_l" pos="0.0443 -0.0004 -0.025"/>
                  <site name="ehl-P7_l" pos="0.0298 0.0041 0.0245"/>
                  <site name="ehl-P8_l" pos="0.0563 0.0034 0.0186"/>
                  <site name="fdl-P6_l" pos="-0.0019 -0.0078 -0.0147"/>
                  <site name="fdl-P7_l" pos="0.0285 -0.0071 -0.0215"/>
                  <site name="fdl-P8_l" pos="0.0441 -0.006 -0.0242"/>
                  <site name="fhl-P6_l" pos="0.0155 -0.0064 0.0265"/>
                  <site name="fhl-P7_l" pos="0.0562 -0.0102 0.0181"/>
                </body>
              </body>
            </body>
          </body>
          <body name="patella_l" pos="-0.00809 -0.40796 0">
            <joint name="knee_angle_beta_translation2_l" type="slide" range="-0.0408267 -0.0108281" axis="0 1 0"/>
            <joint name="knee_angle_beta_translation1_l" type="slide" range="-0.0227731 0.0524192" axis="1 0 0"/>
            <joint name="knee_angle_beta_rotation1_l" range="-1.79241 0.010506"/>
            <geom name="patella_l" quat="1 0 0 0" type="mesh" mesh="l_patella"/>
            <site name="recfem-P2_l" pos="0.01 0.049 -0.0007"/>
            <site name="recfem-P3_l" pos="0.0121 0.0437 0.001"/>
            <site name="recfem-P4_l" pos="0.005 0.0025 0"/>
            <site name="vasint-P3_l" pos="0.0058 0.048 0.0006"/>
            <site name="vasint-P4_l" pos="0.005 0.0025 0.0004"/>
            <site name="vaslat-P3_l" pos="0.0103 0.0423 -0.0141"/>
            <site name="vaslat-P4_l" pos="0.005 0.0025 -0.0073"/>
            <site name="vasmed-P3_l" pos="0.0063 0.0445 0.017"/>
            <site name="vasmed-P4_l" pos="0.005 0.0025 0.0085"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <tendon>
    <spatial name="addbrev_r_tendon" class="myolegs_muscle" springlength="0.0354503">
      <site site="addbrev-P1_r"/>
      <geom geom="AB_at_femshaft_wrap_r" sidesite="AB_at_femshaft_site_addbrev_r"/>
      <site site="addbrev-P2_r"/>
    </spatial>
    <spatial name="addlong_r_tendon" class="myolegs_muscle" springlength="0.131799">
      <site site="addlong-P1_r"/>
      <geom geom="AL_at_femshaft_wrap_r" sidesite="AL_at_femshaft_site_addlong_r"/>
      <site site="addlong-P2_r"/>
    </spatial>
    <spatial name="addmagDist_r_tendon" class="myolegs_muscle" springlength="0.0873807">
      <site site="addmagDist-P1_r"/>
      <geom geom="AMdist_at_femshaft_wrap_r" sidesite="AMdist_at_femshaft_site_addmagDist_r"/>
      <site site="addmagDist-P2_r"/>
    </spatial>
    <spatial name="addmagIsch_r_tendon" class="myolegs_muscle" springlength="0.216343">
      <site site="addmagIsch-P1_r"/>
      <geom geom="AMisch_at_condyles_wrap_r" sidesite="AMisch_at_condyles_site_addmagIsch_r"/>
      <site site="addmagIsch-P2_r"/>
    </spatial>
    <spatial name="addmagMid_r_tendon" class="myolegs_muscle" springlength="0.0466277">
      <site site="addmagMid-P1_r"/>
      <geom geom="AMmid_at_femshaft_wrap_r" sidesite="AMmid_at_femshaft_site_addmagMid_r"/>
      <site site="addmagMid-P2_r"/>
    </spatial>
    <spatial name="addmagProx_r_tendon" class="myolegs_muscle" springlength="0.0403241">
      <site site="addmagProx-P1_r"/>
      <geom geom="AMprox_at_femshaft_wrap_r" sidesite="AMprox_at_femshaft_site_addmagProx_r"/>
      <site site="addmagProx-P2_r"/>
    </spatial>
    <spatial name="bflh_r_tendon" class="myolegs_muscle" springlength="0.325227">
      <site site="bflh-P1_r"/>
      <site site="bflh-P2_r"/>
      <site site="bflh-P3_r"/>
    </spatial>
    <spatial name="bfsh_r_tendon" class="myolegs_muscle" springlength="0.105817">
      <site site="bfsh-P1_r"/>
      <geom geom="BF_at_gastroc_wrap_r" sidesite="BF_at_gastroc_site_bfsh_r"/>
      <site site="bfsh-P2_r"/>
    </spatial>
    <spatial name="edl_r_tendon" class="myolegs_muscle" springlength="0.368875">
      <site site="edl-P1_r"/>
      <site site="edl-P2_r"/>
      <site site="edl-P3_r"/>
      <site site="edl-P4_r"/>
      <site site="edl-P5_r"/>
      <site site="edl-P6_r"/>
    </spatial>
    <spatial name="ehl_r_tendon" class="myolegs_muscle" springlength="0.326795">
      <site site="ehl-P1_r"/>
      <site site="ehl-P2_r"/>
      <site site="ehl-P3_r"/>
      <site site="ehl-P4_r"/>
      <site site="ehl-P5_r"/>
      <site site="ehl-P6_r"/>
      <site site="ehl-P7_r"/>
      <site site="ehl-P8_r"/>
    </spatial>
    <spatial name="fdl_r_tendon" class="myolegs_muscle" springlength="0.378773">
      <site site="fdl-P1_r"/>
      <site site="fdl-P2_r"/>
      <site site="fdl-P3_r"/>
      <site site="fdl-P4_r"/>
      <site site="fdl-P5_r"/>
      <site site="fdl-P6_r"/>
      <site site="fdl-P7_r"/>
      <site site="fdl-P8_r"/>
    </spatial>
    <spatial name="fhl_r_tendon" class="myolegs_muscle" springlength="0.35434">
      <site site="fhl-P1_r"/>
      <site site="fhl-P2_r"/>
      <site site="fhl-P3_r"/>
      <site site="fhl-P4_r"/>
      <site site="fhl-P5_r"/>
      <site site="fhl-P6_r"/>
      <site site="fhl-P7_r"/>
    </spatial>
    <spatial name="gaslat_r_tendon" class="myolegs_muscle" springlength="0.37607">
      <site site="gaslat-P1_r"/>
      <geom geom="GasLat_at_shank_wrap_r" sidesite="GasLat_at_shank_site_gaslat_r"/>
      <site site="gaslat-P2_r"/>
    </spatial>
    <spatial name="gasmed_r_tendon" class="myolegs_muscle" springlength="0.398716">
      <site site="gasmed-P1_r"/>
      <geom geom="GasMed_at_shank_wrap_r" sidesite="GasMed_at_shank_site_gasmed_r"/>
      <site site="gasmed-P2_r"/>
    </spatial>
    <spatial name="glmax1_r_tendon" class="myolegs_muscle" springlength="0.0488409">
      <site site="glmax1-P1_r"/>
      <site site="glmax1-P2_r"/>
      <site site="glmax1-P3_r"/>
      <site site="glmax1-P4_r"/>
    </spatial>
    <spatial name="glmax2_r_tendon" class="myolegs_muscle" springlength="0.0678872">
      <site site="glmax2-P1_r"/>
      <site site="glmax2-P2_r"/>
      <site site="glmax2-P3_r"/>
      <site site="glmax2-P4_r"/>
    </spatial>
    <spatial name="glmax3_r_tendon" class="myolegs_muscle" springlength="0.0697166">
      <site site="glmax3-P1_r"/>
      <site site="glmax3-P2_r"/>
      <geom geom="Gmax3_at_pelvis_wrap_r" sidesite="Gmax3_at_pelvis_site_glmax3_r"/>
      <site site="glmax3-P3_r"/>
      <site site="glmax3-P4_r"/>
    </spatial>
    <spatial name="glmed1_r_tendon" class="myolegs_muscle" springlength="0.0558168">
      <site site="glmed1-P1_r"/>
      <site site="glmed1-P2_r"/>
    </spatial>
    <spatial name="glmed2_r_tendon" class="myolegs_muscle" springlength="0.0652488">
      <site site="glmed2-P1_r"/>
      <site site="glmed2-P2_r"/>
    </spatial>
    <spatial name="glmed3_r_tendon" class="myolegs_muscle" springlength="0.0452328">
      <site site="glmed3-P1_r"/>
      <site site="glmed3-P2_r"/>
    </spatial>
    <spatial name="glmin1_r_tendon" class="myolegs_muscle" springlength="0.0161378">
      <site site="glmin1-P1_r"/>
      <site site="glmin1-P2_r"/>
    </spatial>
    <spatial name="glmin2_r_tendon" class="myolegs_muscle" springlength="0.0260991">
      <site site="glmin2-P1_r"/>
      <site site="glmin2-P2_r"/>
    </spatial>
    <spatial name="glmin3_r_tendon" class="myolegs_muscle" springlength="0.0508725">
      <site site="glmin3-P1_r"/>
      <site site="glmin3-P2_r"/>
    </spatial>
    <spatial name="grac_r_tendon" class="myolegs_muscle" springlength="0.172014">
      <site site="grac-P1_r"/>
      <geom geom="GR_at_condyles_wrap_r" sidesite="GR_at_condyles_site_grac_r"/>
      <site site="grac-P2_r"/>
      <site site="grac-P3_r"/>
    </spatial>
    <spatial name="iliacus_r_tendon" class="myolegs_muscle" springlength="0.0961207">
      <site site="iliacus-P1_r"/>
      <site site="iliacus-P2_r"/>
      <geom geom="IL_at_brim_wrap_r" sidesite="IL_at_brim_site_iliacus_r"/>
      <site site="iliacus-P3_r"/>
      <site site="iliacus-P4_r"/>
    </spatial>
    <spatial name="perbrev_r_tendon" class="myolegs_muscle" springlength="0.147528">
      <site site="perbrev-P1_r"/>
      <site site="perbrev-P2_r"/>
      <site site="perbrev-P3_r"/>
      <site site="perbrev-P4_r"/>
      <site site="perbrev-P5_r"/>
    </spatial>
    <spatial name="perlong_r_tendon" class="myolegs_muscle" springlength="0.332221">
      <site site="perlong-P1_r"/>
      <site site="perlong-P2_r"/>
      <site site="perlong-P3_r"/>
      <site site="perlong-P4_r"/>
      <site site="perlong-P5_r"/>
      <site site="perlong-P6_r"/>
      <site site="perlong-P7_r"/>
    </spatial>
    <spatial name="piri_r_tendon" class="myolegs_muscle" springlength="0.114906">
      <site site="piri-P1_r"/>
      <site site="piri-P2_r"/>
      <site site="piri-P3_r"/>
    </spatial>
    <spatial name="psoas_r_tendon" class="myolegs_muscle" springlength="0.0995432">
      <site site="psoas-P1_r"/>
      <site site="psoas-P2_r"/>
      <site site="psoas-P3_r"/>
      <site site="psoas-P4_r"/>
    </spatial>
    <spatial name="recfem_r_tendon" class="myolegs_muscle" springlength="0.448494">
      <site site="recfem-P1_r"/>
      <geom geom="KnExt_at_fem_wrap_r" sidesite="KnExt_at_fem_site_recfem_r"/>
      <site site="recfem-P2_r"/>
      <site site="recfem-P3_r"/>
      <site site="recfem-P4_r"/>
      <site site="recfem-P5_r"/>
    </spatial>
    <spatial name="sart_r_tendon" class="myolegs_muscle" springlength="0.124">
      <site site="sart-P1_r"/>
      <site site="sart-P2_r"/>
      <site site="sart-P3_r"/>
      <site site="sart-P4_r"/>
      <site site="sart-P5_r"/>
    </spatial>
    <spatial name="semimem_r_tendon" class="myolegs_muscle" springlength="0.347586">
      <site site="semimem-P1_r"/>
      <geom geom="SM_at_condyles_wrap_r" sidesite="SM_at_condyles_site_semimem_r"/>
      <site site="semimem-P2_r"/>
    </spatial>
    <spatial name="semiten_r_tendon" class="myolegs_muscle" springlength="0.247199">
      <site site="semiten-P1_r"/>
      <geom geom="ST_at_condyles_wrap_r" sidesite="ST_at_condyles_site_semiten_r"/>
      <site site="semiten-P2_r"/>
      <site site="semiten-P3_r"/>
    </spatial>
    <spatial name="soleus_r_tendon" class="myolegs_muscle" springlength="0.276756">
      <site site="soleus-P1_r"/>
      <site site="soleus-P2_r"/>
    </spatial>
    <spatial name="tfl_r_tendon" class="myolegs_muscle" springlength="0.449497">
      <site site="tfl-P1_r"/>
      <site site="tfl-P2_r"/>
      <site site="tfl-P3_r"/>
      <site site="tfl-P4_r"/>
    </spatial>
    <spatial name="tibant_r_tendon" class="myolegs_muscle" springlength="0.240461">
      <site site="tibant-P1_r"/>
      <site site="tibant-P2_r"/>
      <site site="tibant-P3_r"/>
      <site site="tibant-P4_r"/>
    </spatial>
    <spatial name="tibpost_r_tendon" class="myolegs_muscle" springlength="0.28078">
      <site site="tibpost-P1_r"/>
      <site site="tibpost-P2_r"/>
      <site site="tibpost-P3_r"/>
      <site site="tibpost-P4_r"/>
    </spatial>
    <spatial name="vasint_r_tendon" class="myolegs_muscle" springlength="0.202211">
      <site site="vasint-P1_r"/>
      <site site="vasint-P2_r"/>
      <geom geom="KnExt_at_fem_wrap_r" sidesite="KnExt_at_fem_site_vasint_r"/>
      <site site="vasint-P3_r"/>
      <site site="vasint-P4_r"/>
      <site site="vasint-P5_r"/>
    </spatial>
    <spatial name="vaslat_r_tendon" class="myolegs_muscle" springlength="0.220601">
      <site site="vaslat-P1_r"/>
      <site site="vaslat-P2_r"/>
      <geom geom="KnExt_at_fem_wrap_r" sidesite="KnExt_at_fem_site_vaslat_r"/>
      <site site="vaslat-P3_r"/>
      <site site="vaslat-P4_r"/>
      <site site="vaslat-P5_r"/>
    </spatial>
    <spatial name="vasmed_r_tendon" class="myolegs_muscle" springlength="0.199904">
      <site site="vasmed-P1_r"/>
      <site site="vasmed-P2_r"/>
      <geom geom="KnExt_at_fem_wrap_r" sidesite="KnExt_at_fem_site_vasmed_r"/>
      <site site="vasmed-P3_r"/>
      <site site="vasmed-P4_r"/>
      <site site="vasmed-P5_r"/>
    </spatial>
    <spatial name="addbrev_l_tendon" class="myolegs_muscle" springlength="0.0354503">
      <site site="addbrev-P1_l"/>
      <geom geom="AB_at_femshaft_wrap_l" sidesite="AB_at_femshaft_site_addbrev_l"/>
      <site site="addbrev-P2_l"/>
    </spatial>
    <spatial name="addlong_l_tendon" class="myolegs_muscle" springlength="0.131799">
      <site site="addlong-P1_l"/>
      <geom geom="AL_at_femshaft_wrap_l" sidesite="AL_at_femshaft_site_addlong_l"/>
      <site site="addlong-P2_l"/>
    </spatial>
    <spatial name="addmagDist_l_tendon" class="myolegs_muscle" springlength="0.0873807">
      <site site="addmagDist-P1_l"/>
      <geom geom="AMdist_at_femshaft_wrap_l" sidesite="AMdist_at_femshaft_site_addmagDist_l"/>
      <site site="addmagDist-P2_l"/>
    </spatial>
    <spatial name="addmagIsch_l_tendon" class="myolegs_muscle" springlength="0.216343">
      <site site="addmagIsch-P1_l"/>
      <geom geom="AMisch_at_condyles_wrap_l" sidesite="AMisch_at_condyles_site_addmagIsch_l"/>
      <site site="addmagIsch-P2_l"/>
    </spatial>
    <spatial name="addmagMid_l_tendon" class="myolegs_muscle" springlength="0.0466277">
      <site site="addmagMid-P1_l"/>
      <geom geom="AMmid_at_femshaft_wrap_l" sidesite="AMmid_at_femshaft_site_addmagMid_l"/>
      <site site="addmagMid-P2_l"/>
    </spatial>
    <spatial name="addmagProx_l_tendon" class="myolegs_muscle" springlength="0.0403241">
      <site site="addmagProx-P1_l"/>
      <geom geom="AMprox_at_femshaft_wrap_l" sidesite="AMprox_at_femshaft_site_addmagProx_l"/>
      <site site="addmagProx-P2_l"/>
    </spatial>
    <spatial name="bflh_l_tendon" class="myolegs_muscle" springlength="0.325227">
      <site site="bflh-P1_l"/>
      <site site="bflh-P2_l"/>
      <site site="bflh-P3_l"/>
    </spatial>
    <spatial name="bfsh_l_tendon" class="myolegs_muscle" springlength="0.105817">
      <site site="bfsh-P1_l"/>
      <geom geom="BF_at_gastroc_wrap_l" sidesite="BF_at_gastroc_site_bfsh_l"/>
      <site site="bfsh-P2_l"/>
    </spatial>
    <spatial name="edl_l_tendon" class="myolegs_muscle" springlength="0.368875">
      <site site="edl-P1_l"/>
      <site site="edl-P2_l"/>
      <site site="edl-P3_l"/>
      <site site="edl-P4_l"/>
      <site site="edl-P5_l"/>
      <site site="edl-P6_l"/>
    </spatial>
    <spatial name="ehl_l_tendon" class="myolegs_muscle" springlength="0.326795">
      <site site="ehl-P1_l"/>
      <site site="ehl-P2_l"/>
      <site site="ehl-P3_l"/>
      <site site="ehl-P4_l"/>
      <site site="ehl-P5_l"/>
      <site site="ehl-P6_l"/>
      <site site="ehl-P7_l"/>
      <site site="ehl-P8_l"/>
    </spatial>
    <spatial name="fdl_l_tendon" class="myolegs_muscle" springlength="0.378773">
      <site site="fdl-P1_l"/>
      <site site="fdl-P2_l"/>
      <site site="fdl-P3_l"/>
      <site site="fdl-P4_l"/>
      <site site="fdl-P5_l"/>
      <site site="fdl-P6_l"/>
      <site site="fdl-P7_l"/>
      <site site="fdl-P8_l"/>
    </spatial>
    <spatial name="fhl_l_tendon" class="myolegs_muscle" springlength="0.35434">
      <site site="fhl-P1_l"/>
      <site site="fhl-P2_l"/>
      <site site="fhl-P3_l"/>
      <site site="fhl-P4_l"/>
      <site site="fhl-P5_l"/>
      <site site="fhl-P6_l"/>
      <site site="fhl-P7_l"/>
    </spatial>
    <spatial name="gaslat_l_tendon" class="myolegs_muscle" springlength="0.37607">
      <site site="gaslat-P1_l"/>
      <geom geom="GasLat_at_shank_wrap_l" sidesite="GasLat_at_shank_site_gaslat_l"/>
      <site site="gaslat-P2_l"/>
    </spatial>
    <spatial name="gasmed_l_tendon" class="myolegs_muscle" springlength="0.398716">
      <site site="gasmed-P1_l"/>
      <geom geom="GasMed_at_shank_wrap_l" sidesite="GasMed_at_shank_site_gasmed_l"/>
      <site site="gasmed-P2_l"/>
    </spatial>
    <spatial name="glmax1_l_tendon" class="myolegs_muscle" springlength="0.0488409">
      <site site="glmax1-P1_l"/>
      <site site="glmax1-P2_l"/>
      <site site="glmax1-P3_l"/>
      <site site="glmax1-P4_l"/>
    </spatial>
    <spatial name="glmax2_l_tendon" class="myolegs_muscle" springlength="0.0678872">
      <site site="glmax2-P1_l"/>
      <site site="glmax2-P2_l"/>
      <site site="glmax2-P3_l"/>
      <site site="glmax2-P4_l"/>
    </spatial>
    <spatial name="glmax3_l_tendon" class="myolegs_muscle" springlength="0.0697166">
      <site site="glmax3-P1_l"/>
      <site site="glmax3-P2_l"/>
      <geom geom="Gmax3_at_pelvis_wrap_l" sidesite="Gmax3_at_pelvis_site_glmax3_l"/>
      <site site="glmax3-P3_l"/>
      <site site="glmax3-P4_l"/>
    </spatial>
    <spatial name="glmed1_l_tendon" class="myolegs_muscle" springlength="0.0558168">
      <site site="glmed1-P1_l"/>
      <site site="glmed1-P2_l"/>
    </spatial>
    <spatial name="glmed2_l_tendon" class="myolegs_muscle" springlength="0.0652488">
      <site site="glmed2-P1_l"/>
      <site site="glmed2-P2_l"/>
    </spatial>
    <spatial name="glmed3_l_tendon" class="myolegs_muscle" springlength="0.0452328">
      <site site="glmed3-P1_l"/>
      <site site="glmed3-P2_l"/>
    </spatial>
    <spatial name="glmin1_l_tendon" class="myolegs_muscle" springlength="0.0161378">
      <site site="glmin1-P1_l"/>
      <site site="glmin1-P2_l"/>
    </spatial>
    <spatial name="glmin2_l_tendon" class="myolegs_muscle" springlength="0.0260991">
      <site site="glmin2-P1_l"/>
      <site site="glmin2-P2_l"/>
    </spatial>
    <spatial name="glmin3_l_tendon" class="myolegs_muscle" springlength="0.0508725">
      <site site="glmin3-P1_l"/>
      <site site="glmin3-P2_l"/>
    </spatial>
    <spatial name="grac_l_tendon" class="myolegs_muscle" springlength="0.172014">
      <site site="grac-P1_l"/>
      <geom geom="GR_at_condyles_wrap_l" sidesite="GR_at_condyles_site_grac_l"/>
      <site site="grac-P2_l"/>
      <site site="grac-P3_l"/>
    </spatial>
    <spatial name="iliacus_l_tendon" class="myolegs_muscle" springlength="0.0961207">
      <site site="iliacus-P1_l"/>
      <site site="iliacus-P2_l"/>
      <geom geom="IL_at_brim_wrap_l" sidesite="IL_at_brim_site_iliacus_l"/>
      <site site="iliacus-P3_l"/>
      <site site="iliacus-P4_l"/>
    </spatial>
    <spatial name="perbrev_l_tendon" class="myolegs_muscle" springlength="0.147528">
      <site site="perbrev-P1_l"/>
      <site site="perbrev-P2_l"/>
      <site site="perbrev-P3_l"/>
      <site site="perbrev-P4_l"/>
      <site site="perbrev-P5_l"/>
    </spatial>
    <spatial name="perlong_l_tendon" class="myolegs_muscle" springlength="0.332221">
      <site site="perlong-P1_l"/>
      <site site="perlong-P2_l"/>
      <site site="perlong-P3_l"/>
      <site site="perlong-P4_l"/>
      <site site="perlong-P5_l"/>
      <site site="perlong-P6_l"/>
      <site site="perlong-P7_l"/>
    </spatial>
    <spatial name="piri_l_tendon" class="myolegs_muscle" springlength="0.114906">
      <site site="piri-P1_l"/>
      <site site="piri-P2_l"/>
      <site site="piri-P3_l"/>
    </spatial>
    <spatial name="psoas_l_tendon" class="myolegs_muscle" springlength="0.0995432">
      <site site="psoas-P1_l"/>
      <site site="psoas-P2_l"/>
      <site site="psoas-P3_l"/>
      <site site="psoas-P4_l"/>
    </spatial>
    <spatial name="recfem_l_tendon" class="myolegs_muscle" springlength="0.448494">
      <site site="recfem-P1_l"/>
      <geom geom="KnExt_at_fem_wrap_l" sidesite="KnExt_at_fem_site_recfem_l"/>
      <site site="recfem-P2_l"/>
      <site site="recfem-P3_l"/>
      <site site="recfem-P4_l"/>
      <site site="recfem-P5_l"/>
    </spatial>
    <spatial name="sart_l_tendon" class="myolegs_muscle" springlength="0.124">
      <site site="sart-P1_l"/>
      <site site="sart-P2_l"/>
      <site site="sart-P3_l"/>
      <site site="sart-P4_l"/>
      <site site="sart-P5_l"/>
    </spatial>
    <spatial name="semimem_l_tendon" class="myolegs_muscle" springlength="0.347586">
      <site site="semimem-P1_l"/>
      <geom geom="SM_at_condyles_wrap_l" sidesite="SM_at_condyles_site_semimem_l"/>
      <site site="semimem-P2_l"/>
    </spatial>
    <spatial name="semiten_l_tendon" class="myolegs_muscle" springlength="0.247199">
      <site site="semiten-P1_l"/>
      <geom geom="ST_at_condyles_wrap_l" sidesite="ST_at_condyles_site_semiten_l"/>
      <site site="semiten-P2_l"/>
      <site site="semiten-P3_l"/>
    </spatial>
    <spatial name="soleus_l_tendon" class="myolegs_muscle" springlength="0.276756">
      <site site="soleus-P1_l"/>
      <site site="soleus-P2_l"/>
    </spatial>
    <spatial name="tfl_l_tendon" class="myolegs_muscle" springlength="0.449497">
      <site site="tfl-P1_l"/>
      <site site="tfl-P2_l"/>
      <site site="tfl-P3_l"/>
      <site site="tfl-P4_l"/>
    </spatial>
    <spatial name="tibant_l_tendon" class="myolegs_muscle" springlength="0.240461">
      <site site="tibant-P1_l"/>
      <site site="tibant-P2_l"/>
      <site site="tibant-P3_l"/>
      <site site="tibant-P4_l"/>
    </spatial>
    <spatial name="tibpost_l_tendon" class="myolegs_muscle" springlength="0.28078">
      <site site="tibpost-P1_l"/>
      <site site="tibpost-P2_l"/>
      <site site="tibpost-P3_l"/>
      <site site="tibpost-P4_l"/>
    </spatial>
    <spatial name="vasint_l_tendon" class="myolegs_muscle" springlength="0.202211">
      <site site="vasint-P1_l"/>
      <site site="vasint-P2_l"/>
      <geom geom="KnExt_at_fem_wrap_l" sidesite="KnExt_at_fem_site_vasint_l"/>
      <site site="vasint-P3_l"/>
      <site site="vasint-P4_l"/>
      <site site="vasint-P5_l"/>
    </spatial>
    <spatial name="vaslat_l_tendon" class="myolegs_muscle" springlength="0.220601">
      <site site="vaslat-P1_l"/>
      <site site="vaslat-P2_l"/>
      <geom geom="KnExt_at_fem_wrap_l" sidesite="KnExt_at_fem_site_vaslat_l"/>
      <site site="vaslat-P3_l"/>
      <site site="vaslat-P4_l"/>
      <site site="vaslat-P5_l"/>
    </spatial>
    <spatial name="vasmed_l_tendon" class="myolegs_muscle" springlength="0.199904">
      <site site="vasmed-P1_l"/>
      <site site="vasmed-P2_l"/>
      <geom geom="KnExt_at_fem_wrap_l" sidesite="KnExt_at_fem_site_vasmed_l"/>
      <site site="vasmed-P3_l"/>
      <site site="vasmed-P4_l"/>
      <site site="vasmed-P5_l"/>
    </spatial>
  </tendon>

  <equality>
    <joint name="knee_angle_translation2_constraint_r" joint1="knee_angle_translation2_r" joint2="knee_angle_r" polycoef="7.69254e-11 0.00587971 -0.00125622 -2.61846e-06 6.24355e-07" solimp="0.9999 0.9999"/>
    <joint name="knee_angle_translation1_constraint_r" joint1="knee_angle_translation1_r" joint2="knee_angle_r" polycoef="9.53733e-08 0.00312879 -0.00230804 0.000561561 5.68366e-07" solimp="0.9999 0.9999"/>
    <joint name="knee_angle_rotation2_constraint_r" joint1="knee_angle_rotation2_r" joint2="knee_angle_r" polycoef="-1.47325e-08 0.0791 -0.0328478 -0.0252183 0.0108321" solimp="0.9999 0.9999"/>
    <joint name="knee_angle_rotation3_constraint_r" joint1="knee_angle_rotation3_r" joint2="knee_angle_r" polycoef="1.08939e-08 0.369499 -0.169478 0.0251643 3.50498e-07" solimp="0.9999 0.9999"/>
    <joint name="knee_angle_beta_translation2_constraint_r" joint1="knee_angle_beta_translation2_r" joint2="knee_angle_r" polycoef="-0.0108281 -0.0487847 0.00927644 0.0131673 -0.00349673" solimp="0.9999 0.9999"/>
    <joint name="knee_angle_beta_translation1_constraint_r" joint1="knee_angle_beta_translation1_r" joint2="knee_angle_r" polycoef="0.0524192 -0.0150188 -0.0340522 0.0133393 -0.000879151" solimp="0.9999 0.9999"/>
    <joint name="knee_angle_beta_rotation1_constraint_r" joint1="knee_angle_beta_rotation1_r" joint2="knee_angle_r" polycoef="0.010506 0.0247615 -1.31647 0.716337 -0.138302" solimp="0.9999 0.9999"/>
    <joint name="knee_angle_translation2_constraint_l" joint1="knee_angle_translation2_l" joint2="knee_angle_l" polycoef="7.69254e-11 0.00587971 -0.00125622 -2.61846e-06 6.24355e-07" solimp="0.9999 0.9999"/>
    <joint name="knee_angle_translation1_constraint_l" joint1="knee_angle_translation1_l" joint2="knee_angle_l" polycoef="9.53733e-08 0.00312879 -0.00230804 0.000561561 5.68366e-07" solimp="0.9999 0.9999"/>
    <joint name="knee_angle_rotation2_constraint_l" joint1="knee_angle_rotation2_l" joint2="knee_angle_l" polycoef="-1.47325e-08 0.0791 -0.0328478 -0.0252183 0.0108321" solimp="0.9999 0.9999"/>
    <joint name="knee_angle_rotation3_constraint_l" joint1="knee_angle_rotation3_l" joint2="knee_angle_l" polycoef="1.08939e-08 0.369499 -0.169478 0.0251643 3.50498e-07" solimp="0.9999 0.9999"/>
    <joint name="knee_angle_beta_translation2_constraint_l" joint1="knee_angle_beta_translation2_l" joint2="knee_angle_l" polycoef="-0.0108281 -0.0487847 0.00927644 0.0131673 -0.00349673" solimp="0.9999 0.9999"/>
    <joint name="knee_angle_beta_translation1_constraint_l" joint1="knee_angle_beta_translation1_l" joint2="knee_angle_l" polycoef="0.0524192 -0.0150188 -0.0340522 0.0133393 -0.000879151" solimp="0.9999 0.9999"/>
    <joint name="knee_angle_beta_rotation1_constraint_l" joint1="knee_angle_beta_rotation1_l" joint2="knee_angle_l" polycoef="0.010506 0.0247615 -1.31647 0.716337 -0.138302" solimp="0.9999 0.9999"/>
  </equality>

  <actuator>
    <general name="addbrev_r" class="myolegs_muscle" tendon="addbrev_r_tendon" lengthrange="0.0748245 0.186181" gainprm="0.381903 1.46199 604.625 1 0.0669801 2.99607 10 1.34206 1.4" biasprm="0.381903 1.46199 604.625 1 0.0669801 2.99607 10 1.34206 1.4"/>
    <general name="addlong_r" class="myolegs_muscle" tendon="addlong_r_tendon" lengthrange="0.170925 0.301499" gainprm="0.361607 1.56839 881.938 1 0.126715 3.5 10 1.50984 1.4" biasprm="0.361607 1.56839 881.938 1 0.126715 3.5 10 1.50984 1.4"/>
    <general name="addmagDist_r" class="myolegs_muscle" tendon="addmagDist_r_tendon" lengthrange="0.202042 0.322261" gainprm="0.647072 1.32551 576.186 1 0.000543367 2.1578 10 1.60782 1.4" biasprm="0.647072 1.32551 576.186 1 0.000543367 2.1578 10 1.60782 1.4"/>
    <general name="addmagIsch_r" class="myolegs_muscle" tendon="addmagIsch_r_tendon" lengthrange="0.319889 0.458011" gainprm="0.662907 1.54717 564.689 1 0.132471 3.5 10 1.6643 1.4" biasprm="0.662907 1.54717 564.689 1 0.132471 3.5 10 1.6643 1.4"/>
    <general name="addmagMid_r" class="myolegs_muscle" tendon="addmagMid_r_tendon" lengthrange="0.112434 0.222784" gainprm="0.477896 1.27927 577.178 1 0.0269359 2.05759 10 1.69396 1.4" biasprm="0.477896 1.27927 577.178 1 0.0269359 2.05759 10 1.69396 1.4"/>
    <general name="addmagProx_r" class="myolegs_muscle" tendon="addmagProx_r_tendon" lengthrange="0.0575158 0.156738" gainprm="0.1628 1.1024 575.376 1 0 1.50093 10 1.38182 1.4" biasprm="0.1628 1.1024 575.376 1 0 1.50093 10 1.38182 1.4"/>
    <general name="bflh_r" class="myolegs_muscle" tendon="bflh_r_tendon" lengthrange="0.311093 0.518283" gainprm="0.1 1.8 1328.94 1 0.05 3.5 10 1.98303 1.4" biasprm="0.1 1.8 1328.94 1 0.05 3.5 10 1.98303 1.4"/>
    <general name="bfsh_r" class="myolegs_muscle" tendon="bfsh_r_tendon" lengthrange="0.150634 0.237936" gainprm="0.406318 1.19782 586.382 1 0 1.59685 10 1.58092 1.4" biasprm="0.406318 1.19782 586.382 1 0 1.59685 10 1.58092 1.4"/>
    <general name="edl_r" class="myolegs_muscle" tendon="edl_r_tendon" lengthrange="0.411859 0.466224" gainprm="0.620259 1.40474 553.241 1 0.319949 3.12081 10 1.35486 1.4" biasprm="0.620259 1.40474 553.241 1 0.319949 3.12081 10 1.35486 1.4"/>
    <general name="ehl_r" class="myolegs_muscle" tendon="ehl_r_tendon" lengthrange="0.378893 0.432312" gainprm="0.696496 1.41065 265.537 1 0.344704 3.25853 10 1.48683 1.4" biasprm="0.696496 1.41065 265.537 1 0.344704 3.25853 10 1.48683 1.4"/>
    <general name="fdl_r" class="myolegs_muscle" tendon="fdl_r_tendon" lengthrange="0.405466 0.433594" gainprm="0.598501 1.22918 332.13 1 0.357129 3.24643 10 1.8954 1.4" biasprm="0.598501 1.22918 332.13 1 0.357129 3.24643 10 1.8954 1.4"/>
    <general name="fhl_r" class="myolegs_muscle" tendon="fhl_r_tendon" lengthrange="0.383982 0.416918" gainprm="0.562474 1.18745 749.779 1 0.292699 2.98554 10 1.03099 1.4" biasprm="0.562474 1.18745 749.779 1 0.292699 2.98554 10 1.03099 1.4"/>
    <general name="gaslat_r" class="myolegs_muscle" tendon="gaslat_r_tendon" lengthrange="0.366291 0.463723" gainprm="0.1 1.49069 1318.66 1 0.05 3.5 10 1.90363 1.4" biasprm="0.1 1.49069 1318.66 1 0.05 3.5 10 1.90363 1.4"/>
    <general name="gasmed_r" class="myolegs_muscle" tendon="gasmed_r_tendon" lengthrange="0.371968 0.472667" gainprm="0.1 1.45 2237.29 1 0.0989568 3.5 10 1.51773 1.4" biasprm="0.1 1.45 2237.29 1 0.0989568 3.5 10 1.51773 1.4"/>
    <general name="glmax1_r" class="myolegs_muscle" tendon="glmax1_r_tendon" lengthrange="0.148932 0.246694" gainprm="0.680894 1.34594 1293.79 1 0 1.99579 10 1.86621 1.4" biasprm="0.680894 1.34594 1293.79 1 0 1.99579 10 1.86621 1.4"/>
    <general name="glmax2_r" class="myolegs_muscle" tendon="glmax2_r_tendon" lengthrange="0.175275 0.290891" gainprm="0.684001 1.42041 1308.46 1 0 3.44601 10 1.22459 1.4" biasprm="0.684001 1.42041 1308.46 1 0 3.44601 10 1.22459 1.4"/>
    <general name="glmax3_r" class="myolegs_muscle" tendon="glmax3_r_tendon" lengthrange="0.297946 0.474778" gainprm="1.36664 1.8 928.184 1 0.824721 3.5 10 1.37074 1.4" biasprm="1.36664 1.8 928.184 1 0.824721 3.5 10 1.37074 1.4"/>
    <general name="glmed1_r" class="myolegs_muscle" tendon="glmed1_r_tendon" lengthrange="0.063342 0.162068" gainprm="0.103084 1.4555 1018.46 1 0 3.49286 10 1.55125 1.4" biasprm="0.103084 1.4555 1018.46 1 0 3.49286 10 1.55125 1.4"/>
    <general name="glmed2_r" class="myolegs_muscle" tendon="glmed2_r_tendon" lengthrange="0.0760304 0.171887" gainprm="0.147694 1.46079 715.019 1 0 3.5 10 1.62169 1.4" biasprm="0.147694 1.46079 715.019 1 0 3.5 10 1.62169 1.4"/>
    <general name="glmed3_r" class="myolegs_muscle" tendon="glmed3_r_tendon" lengthrange="0.0544219 0.156121" gainprm="0.125877 1.51901 828.084 1 0 3.5 10 1.38543 1.4" biasprm="0.125877 1.51901 828.084 1 0 3.5 10 1.38543 1.4"/>
    <general name="glmin1_r" class="myolegs_muscle" tendon="glmin1_r_tendon" lengthrange="0.0229136 0.11449" gainprm="0.1 1.44635 357.161 1 0.0576443 3.07057 10 1.2057 1.4" biasprm="0.1 1.44635 357.161 1 0.0576443 3.07057 10 1.2057 1.4"/>
    <general name="glmin2_r" class="myolegs_muscle" tendon="glmin2_r_tendon" lengthrange="0.0298796 0.115728" gainprm="0.1 1.60052 392.017 1 0.05 3.5 10 1.20071 1.4" biasprm="0.1 1.60052 392.017 1 0.05 3.5 10 1.20071 1.4"/>
    <general name="glmin3_r" class="myolegs_muscle" tendon="glmin3_r_tendon" lengthrange="0.0345943 0.11994" gainprm="0.1 1.8 386.063 1 0.0906571 3.5 10 1.40703 1.4" biasprm="0.1 1.8 386.063 1 0.0906571 3.5 10 1.40703 1.4"/>
    <general name="grac_r" class="myolegs_muscle" tendon="grac_r_tendon" lengthrange="0.320644 0.541993" gainprm="0.652458 1.62414 280.917 1 0.00265608 3.5 10 0.938556 1.4" biasprm="0.652458 1.62414 280.917 1 0.00265608 3.5 10 0.938556 1.4"/>
    <general name="iliacus_r" class="myolegs_muscle" tendon="iliacus_r_tendon" lengthrange="0.122191 0.22798" gainprm="0.24456 1.23695 977.408 1 0.0058227 1.83512 10 1.82107 1.4" biasprm="0.24456 1.23695 977.408 1 0.0058227 1.83512 10 1.82107 1.4"/>
    <general name="perbrev_r" class="myolegs_muscle" tendon="perbrev_r_tendon" lengthrange="0.185892 0.207535" gainprm="0.845027 1.32175 496.045 1 0.461019 3.09903 10 1.80009 1.4" biasprm="0.845027 1.32175 496.045 1 0.461019 3.09903 10 1.80009 1.4"/>
    <general name="perlong_r" class="myolegs_muscle" tendon="perlong_r_tendon" lengthrange="0.373688 0.398423" gainprm="0.816281 1.3032 993.42 1 0.530617 3.45831 10 1.14971 1.4" biasprm="0.816281 1.3032 993.42 1 0.530617 3.45831 10 1.14971 1.4"/>
    <general name="piri_r" class="myolegs_muscle" tendon="piri_r_tendon" lengthrange="0.0953594 0.167006" gainprm="0.1 1.8 819.319 1 0.1 3.5 10 1.62632 1.4" biasprm="0.1 1.8 819.319 1 0.1 3.5 10 1.62632 1.4"/>
    <general name="psoas_r" class="myolegs_muscle" tendon="psoas_r_tendon" lengthrange="0.157716 0.231585" gainprm="0.497633 1.12953 1385.41 1 0.0134813 1.52019 10 1.47869 1.4" biasprm="0.497633 1.12953 1385.41 1 0.0134813 1.52019 10 1.47869 1.4"/>
    <general name="recfem_r" class="myolegs_muscle" tendon="recfem_r_tendon" lengthrange="0.423402 0.713662" gainprm="0.1 1.8 2211.57 1 0.1 3.5 10 1.78166 1.4" biasprm="0.1 1.8 2211.57 1 0.1 3.5 10 1.78166 1.4"/>
    <general name="sart_r" class="myolegs_muscle" tendon="sart_r_tendon" lengthrange="0.366668 0.595265" gainprm="0.602155 1.16939 245.514 1 0 3.5 10 0.806615 1.4" biasprm="0.602155 1.16939 245.514 1 0 3.5 10 0.806615 1.4"/>
    <general name="semimem_r" class="myolegs_muscle" tendon="semimem_r_tendon" lengthrange="0.299644 0.504801" gainprm="0.1 1.8 2249.55 1 0.0886069 3.5 10 1.07055 1.4" biasprm="0.1 1.8 2249.55 1 0.0886069 3.5 10 1.07055 1.4"/>
    <general name="semiten_r" class="myolegs_muscle" tendon="semiten_r_tendon" lengthrange="0.322408 0.572642" gainprm="0.389685 1.68623 583.121 1 0 3.5 10 1.57478 1.4" biasprm="0.389685 1.68623 583.121 1 0 3.5 10 1.57478 1.4"/>
    <general name="soleus_r" class="myolegs_muscle" tendon="soleus_r_tendon" lengthrange="0.292617 0.343605" gainprm="0.360484 1.51929 5322.19 1 0.142043 3.39743 10 1.5467 1.4" biasprm="0.360484 1.51929 5322.19 1 0.142043 3.39743 10 1.5467 1.4"/>
    <general name="tfl_r" class="myolegs_muscle" tendon="tfl_r_tendon" lengthrange="0.373121 0.588421" gainprm="0.1 1.46235 265.756 1 0.1 3.28179 10 1.33831 1.4" biasprm="0.1 1.46235 265.756 1 0.1 3.28179 10 1.33831 1.4"/>
    <general name="tibant_r" class="myolegs_muscle" tendon="tibant_r_tendon" lengthrange="0.28151 0.335308" gainprm="0.601012 1.38869 1152.86 1 0.241731 2.70077 10 1.34727 1.4" biasprm="0.601012 1.38869 1152.86 1 0.241731 2.70077 10 1.34727 1.4"/>
    <general name="tibpost_r" class="myolegs_muscle" tendon="tibpost_r_tendon" lengthrange="0.304488 0.327305" gainprm="0.627194 1.23083 1434.86 1 0.363757 2.9639 10 1.34057 1.4" biasprm="0.627194 1.23083 1434.86 1 0.363757 2.9639 10 1.34057 1.4"/>
    <general name="vasint_r" class="myolegs_muscle" tendon="vasint_r_tendon" lengthrange="0.282067 0.454352" gainprm="0.804197 1.8 1759.46 1 0.408078 3.5 10 0.993224 1.4" biasprm="0.804197 1.8 1759.46 1 0.408078 3.5 10 0.993224 1.4"/>
    <general name="vaslat_r" class="myolegs_muscle" tendon="vaslat_r_tendon" lengthrange="0.295592 0.476057" gainprm="0.754438 1.8 5318.07 1 0.3408 3.5 10 2 1.4" biasprm="0.754438 1.8 5318.07 1 0.3408 3.5 10 2 1.4"/>
    <general name="vasmed_r" class="myolegs_muscle" tendon="vasmed_r_tendon" lengthrange="0.311214 0.356041" gainprm="1.14989 1.61299 2423.69 1 0.682608 3.5 10 1.40617 1.4" biasprm="1.14989 1.61299 2423.69 1 0.682608 3.5 10 1.40617 1.4"/>
    <general name="addbrev_l" class="myolegs_muscle" tendon="addbrev_l_tendon" lengthrange="0.0748245 0.186181" gainprm="0.381903 1.46199 604.625 1 0.0669801 2.99607 10 1.34206 1.4" biasprm="0.381903 1.46199 604.625 1 0.0669801 2.99607 10 1.34206 1.4"/>
    <general name="addlong_l" class="myolegs_muscle" tendon="addlong_l_tendon" lengthrange="0.170925 0.301499" gainprm="0.361607 1.56839 881.938 1 0.126715 3.5 10 1.50984 1.4" biasprm="0.361607 1.56839 881.938 1 0.126715 3.5 10 1.50984 1.4"/>
    <general name="addmagDist_l" class="myolegs_muscle" tendon="addmagDist_l_tendon" lengthrange="0.202042 0.322261" gainprm="0.647072 1.32551 576.186 1 0.000543367 2.1578 10 1.60782 1.4" biasprm="0.647072 1.32551 576.186 1 0.000543367 2.1578 10 1.60782 1.4"/>
    <general name="addmagIsch_l" class="myolegs_muscle" tendon="addmagIsch_l_tendon" lengthrange="0.319889 0.458011" gainprm="0.662907 1.54717 564.689 1 0.132471 3.5 10 1.6643 1.4" biasprm="0.662907 1.54717 564.689 1 0.132471 3.5 10 1.6643 1.4"/>
    <general name="addmagMid_l" class="myolegs_muscle" tendon="addmagMid_l_tendon" lengthrange="0.112434 0.222784" gainprm="0.477896 1.27927 577.178 1 0.0269359 2.05759 10 1.69396 1.4" biasprm="0.477896 1.27927 577.178 1 0.0269359 2.05759 10 1.69396 1.4"/>
    <general name="addmagProx_l" class="myolegs_muscle" tendon="addmagProx_l_tendon" lengthrange="0.0575158 0.156738" gainprm="0.1628 1.1024 575.376 1 0 1.50093 10 1.38182 1.4" biasprm="0.1628 1.1024 575.376 1 0 1.50093 10 1.38182 1.4"/>
    <general name="bflh_l" class="myolegs_muscle" tendon="bflh_l_tendon" lengthrange="0.311093 0.518283" gainprm="0.1 1.8 1328.94 1 0.05 3.5 10 1.98303 1.4" biasprm="0.1 1.8 1328.94 1 0.05 3.5 10 1.98303 1.4"/>
    <general name="bfsh_l" class="myolegs_muscle" tendon="bfsh_l_tendon" lengthrange="0.150634 0.237936" gainprm="0.406318 1.19782 586.382 1 0 1.59685 10 1.58092 1.4" biasprm="0.406318 1.19782 586.382 1 0 1.59685 10 1.58092 1.4"/>
    <general name="edl_l" class="myolegs_muscle" tendon="edl_l_tendon" lengthrange="0.411859 0.466224" gainprm="0.620259 1.40474 553.241 1 0.319949 3.12081 10 1.35486 1.4" biasprm="0.620259 1.40474 553.241 1 0.319949 3.12081 10 1.35486 1.4"/>
    <general name="ehl_l" class="myolegs_muscle" tendon="ehl_l_tendon" lengthrange="0.378893 0.432312" gainprm="0.696496 1.41065 265.537 1 0.344704 3.25853 10 1.48683 1.4" biasprm="0.696496 1.41065 265.537 1 0.344704 3.25853 10 1.48683 1.4"/>
    <general name="fdl_l" class="myolegs_muscle" tendon="fdl_l_tendon" lengthrange="0.405466 0.433594" gainprm="0.598501 1.22918 332.13 1 0.357129 3.24643 10 1.8954 1.4" biasprm="0.598501 1.22918 332.13 1 0.357129 3.24643 10 1.8954 1.4"/>
    <general name="fhl_l" class="myolegs_muscle" tendon="fhl_l_tendon" lengthrange="0.383982 0.416918" gainprm="0.562474 1.18745 749.779 1 0.292699 2.98554 10 1.03099 1.4" biasprm="0.562474 1.18745 749.779 1 0.292699 2.98554 10 1.03099 1.4"/>
    <general name="gaslat_l" class="myolegs_muscle" tendon="gaslat_l_tendon" lengthrange="0.366291 0.463723" gainprm="0.1 1.49069 1318.66 1 0.05 3.5 10 1.90363 1.4" biasprm="0.1 1.49069 1318.66 1 0.05 3.5 10 1.90363 1.4"/>
    <general name="gasmed_l" class="myolegs_muscle" tendon="gasmed_l_tendon" lengthrange="0.371968 0.472667" gainprm="0.1 1.45 2237.29 1 0.0989568 3.5 10 1.51773 1.4" biasprm="0.1 1.45 2237.29 1 0.0989568 3.5 10 1.51773 1.4"/>
    <general name="glmax1_l" class="myolegs_muscle" tendon="glmax1_l_tendon" lengthrange="0.148932 0.246694" gainprm="0.680894 1.34594 1293.79 1 0 1.99579 10 1.86621 1.4" biasprm="0.680894 1.34594 1293.79 1 0 1.99579 10 1.86621 1.4"/>
    <general name="glmax2_l" class="myolegs_muscle" tendon="glmax2_l_tendon" lengthrange="0.175275 0.290891" gainprm="0.684001 1.42041 1308.46 1 0 3.44601 10 1.22459 1.4" biasprm="0.684001 1.42041 1308.46 1 0 3.44601 10 1.22459 1.4"/>
    <general name="glmax3_l" class="myolegs_muscle" tendon="glmax3_l_tendon" lengthrange="0.297946 0.474778" gainprm="1.36664 1.8 928.184 1 0.824721 3.5 10 1.37074 1.4" biasprm="1.36664 1.8 928.184 1 0.824721 3.5 10 1.37074 1.4"/>
    <general name="glmed1_l" class="myolegs_muscle" tendon="glmed1_l_tendon" lengthrange="0.063342 0.162068" gainprm="0.103084 1.4555 1018.46 1 0 3.49286 10 1.55125 1.4" biasprm="0.103084 1.4555 1018.46 1 0 3.49286 10 1.55125 1.4"/>
    <general name="glmed2_l" class="myolegs_muscle" tendon="glmed2_l_tendon" lengthrange="0.0760304 0.171887" gainprm="0.147694 1.46079 715.019 1 0 3.5 10 1.62169 1.4" biasprm="0.147694 1.46079 715.019 1 0 3.5 10 1.62169 1.4"/>
    <general name="glmed3_l" class="myolegs_muscle" tendon="glmed3_l_tendon" lengthrange="0.0544219 0.156121" gainprm="0.125877 1.51901 828.084 1 0 3.5 10 1.38543 1.4" biasprm="0.125877 1.51901 828.084 1 0 3.5 10 1.38543 1.4"/>
    <general name="glmin1_l" class="myolegs_muscle" tendon="glmin1_l_tendon" lengthrange="0.0229136 0.11449" gainprm="0.1 1.44635 357.161 1 0.0576443 3.07057 10 1.2057 1.4" biasprm="0.1 1.44635 357.161 1 0.0576443 3.07057 10 1.2057 1.4"/>
    <general name="glmin2_l" class="myolegs_muscle" tendon="glmin2_l_tendon" lengthrange="0.0298796 0.115728" gainprm="0.1 1.60052 392.017 1 0.05 3.5 10 1.20071 1.4" biasprm="0.1 1.60052 392.017 1 0.05 3.5 10 1.20071 1.4"/>
    <general name="glmin3_l" class="myolegs_muscle" tendon="glmin3_l_tendon" lengthrange="0.0345943 0.11994" gainprm="0.1 1.8 386.063 1 0.0906571 3.5 10 1.40703 1.4" biasprm="0.1 1.8 386.063 1 0.0906571 3.5 10 1.40703 1.4"/>
    <general name="grac_l" class="myolegs_muscle" tendon="grac_l_tendon" lengthrange="0.320644 0.541993" gainprm="0.652458 1.62414 280.917 1 0.00265608 3.5 10 0.938556 1.4" biasprm="0.652458 1.62414 280.917 1 0.00265608 3.5 10 0.938556 1.4"/>
    <general name="iliacus_l" class="myolegs_muscle" tendon="iliacus_l_tendon" lengthrange="0.122191 0.22798" gainprm="0.24456 1.23695 977.408 1 0.0058227 1.83512 10 1.82107 1.4" biasprm="0.24456 1.23695 977.408 1 0.0058227 1.83512 10 1.82107 1.4"/>
    <general name="perbrev_l" class="myolegs_muscle" tendon="perbrev_l_tendon" lengthrange="0.185892 0.207535" gainprm="0.845027 1.32175 496.045 1 0.461019 3.09903 10 1.80009 1.4" biasprm="0.845027 1.32175 496.045 1 0.461019 3.09903 10 1.80009 1.4"/>
    <general name="perlong_l" class="myolegs_muscle" tendon="perlong_l_tendon" lengthrange="0.373688 0.398423" gainprm="0.816281 1.3032 993.42 1 0.530617 3.45831 10 1.14971 1.4" biasprm="0.816281 1.3032 993.42 1 0.530617 3.45831 10 1.14971 1.4"/>
    <general name="piri_l" class="myolegs_muscle" tendon="piri_l_tendon" lengthrange="0.0953594 0.167006" gainprm="0.1 1.8 819.319 1 0.1 3.5 10 1.62632 1.4" biasprm="0.1 1.8 819.319 1 0.1 3.5 10 1.62632 1.4"/>
    <general name="psoas_l" class="myolegs_muscle" tendon="psoas_l_tendon" lengthrange="0.157716 0.231585" gainprm="0.497633 1.12953 1385.41 1 0.0134813 1.52019 10 1.47869 1.4" biasprm="0.497633 1.12953 1385.41 1 0.0134813 1.52019 10 1.47869 1.4"/>
    <general name="recfem_l" class="myolegs_muscle" tendon="recfem_l_tendon" lengthrange="0.423402 0.713662" gainprm="0.1 1.8 2211.57 1 0.1 3.5 10 1.78166 1.4" biasprm="0.1 1.8 2211.57 1 0.1 3.5 10 1.78166 1.4"/>
    <general name="sart_l" class="myolegs_muscle" tendon="sart_l_tendon" lengthrange="0.366668 0.595265" gainprm="0.602155 1.16939 245.514 1 0 3.5 10 0.806615 1.4" biasprm="0.602155 1.16939 245.514 1 0 3.5 10 0.806615 1.4"/>
    <general name="semimem_l" class="myolegs_muscle" tendon="semimem_l_tendon" lengthrange="0.299644 0.504801" gainprm="0.1 1.8 2249.55 1 0.0886069 3.5 10 1.07055 1.4" biasprm="0.1 1.8 2249.55 1 0.0886069 3.5 10 1.07055 1.4"/>
    <general name="semiten_l" class="myolegs_muscle" tendon="semiten_l_tendon" lengthrange="0.322408 0.572642" gainprm="0.389685 1.68623 583.121 1 0 3.5 10 1.57478 1.4" biasprm="0.389685 1.68623 583.121 1 0 3.5 10 1.57478 1.4"/>
    <general name="soleus_l" class="myolegs_muscle" tendon="soleus_l_tendon" lengthrange="0.292617 0.343605" gainprm="0.360484 1.51929 5322.19 1 0.142043 3.39743 10 1.5467 1.4" biasprm="0.360484 1.51929 5322.19 1 0.142043 3.39743 10 1.5467 1.4"/>
    <general name="tfl_l" class="myolegs_muscle" tendon="tfl_l_tendon" lengthrange="0.373121 0.588421" gainprm="0.1 1.46235 265.756 1 0.1 3.28179 10 1.33831 1.4" biasprm="0.1 1.46235 265.756 1 0.1 3.28179 10 1.33831 1.4"/>
    <general name="tibant_l" class="myolegs_muscle" tendon="tibant_l_tendon" lengthrange="0.28151 0.335308" gainprm="0.601012 1.38869 1152.86 1 0.241731 2.70077 10 1.34727 1.4" biasprm="0.601012 1.38869 1152.86 1 0.241731 2.70077 10 1.34727 1.4"/>
    <general name="tibpost_l" class="myolegs_muscle" tendon="tibpost_l_tendon" lengthrange="0.304488 0.327305" gainprm="0.627194 1.23083 1434.86 1 0.363757 2.9639 10 1.34057 1.4" biasprm="0.627194 1.23083 1434.86 1 0.363757 2.9639 10 1.34057 1.4"/>
    <general name="vasint_l" class="myolegs_muscle" tendon="vasint_l_tendon" lengthrange="0.282067 0.454352" gainprm="0.804197 1.8 1759.46 1 0.408078 3.5 10 0.993224 1.4" biasprm="0.804197 1.8 1759.46 1 0.408078 3.5 10 0.993224 1.4"/>
    <general name="vaslat_l" class="myolegs_muscle" tendon="vaslat_l_tendon" lengthrange="0.295592 0.476057" gainprm="0.754438 1.8 5318.07 1 0.3408 3.5 10 2 1.4" biasprm="0.754438 1.8 5318.07 1 0.3408 3.5 10 2 1.4"/>
    <general name="vasmed_l" class="myolegs_muscle" tendon="vasmed_l_tendon" lengthrange="0.311214 0.356041" gainprm="1.14989 1.61299 2423.69 1 0.682608 3.5 10 1.40617 1.4" biasprm="1.14989 1.61299 2423.69 1 0.682608 3.5 10 1.40617 1.4"/>
  </actuator>

  <sensor>
    <touch site="foot_touch_r" name="r_foot"/>
    <touch site="toes_touch_r" name="r_toes"/>
    <touch site="foot_touch_l" name="l_foot"/>
    <touch site="toes_touch_l" name="l_toes"/>
  </sensor>
</mujoco>
