// Coelophysis bauri: whole-body + right-hindlimb musculoskeletal model, reconstructed from the
// numbers of Bishop, Cuff & Hutchinson (2021) "How to build a dinosaur" (Paleobiology 47:1-38).
// No scans are public: every length, mass and attachment below is computed or estimated in this
// script. README.md (this folder) documents each assumption and its source.
//
// Frames (OpenSim convention): x cranial, y dorsal (up), z to the right; gravity -y.
// Units: metres, kilograms, kg m^2; angles in DEGREES (`_deg` options).
// Neutral pose (all coordinates 0 except pelvis_ty): limb segments vertical (the long axis of each
// segment points at its proximal joint centre), pes horizontal with digit III pointing +x.
// Sign of every pin / jcs flexion coordinate: rotation of the distal segment about +z; for a
// segment hanging down a positive value swings its distal end cranially. Anatomically that is
// hip flexion (+), knee EXTENSION (+, so knee flexion is negative), ankle flexion (+,
// dorsiflexion) and digital EXTENSION at the MTP (+, so digital flexion is negative).

model("coelophysis");
wrap_mode("geodesic");

// ---------------------------------------------------------------------------------------------
// 1. Global numbers of the paper
// ---------------------------------------------------------------------------------------------
let G = 9.81;                       // m/s^2 (the paper's BW uses 9.81: 25.517/2.6 ~ 9.81)
let BODY_MASS = 13.1;               // kg, "total mass of our complete model was 13.1 kg"
let LIMB_MASS = 1.14;               // kg, "a mass of the hindlimb in the model of 1.14 kg"
let BW = BODY_MASS * G;             // 128.511 N
let HIP_HEIGHT = 64.04 / BW;        // 0.49832 m: MTP reserve 64.04 N m = BW x neutral hip height

// ---------------------------------------------------------------------------------------------
// 2. Segment lengths (Table 1 proportions; joint spacing of Hutchinson et al. 2005)
// ---------------------------------------------------------------------------------------------
let TIBIA_REL = 1.24;               // Table 1, CMNH 10971: tibia / femur
// The guesses are parameters (`paleomech sensitivity scenes/coelophysis` varies each over its
// range; the script sees the nominal value unless asked otherwise).
let MT_REL = param("metatarsus_to_femur", #{ nominal: 0.70, lo: 0.60, hi: 0.80, unit: "1",
    source: "assumption (README): metatarsal III / femur is not in Table 1; range ±0.10" });
let DIGIT3_REL = param("digit3_to_femur", #{ nominal: 0.60, lo: 0.50, hi: 0.70, unit: "1",
    source: "assumption (README): pedal digit III / femur; range ±0.10" });
let PES_DROP = param("pes_drop", #{ nominal: 0.006, lo: 0.003, hi: 0.009, unit: "m",
    source: "assumption (README): MTP joint centre above the sole; range ±3 mm" });
let SP_FEMUR = 0.075;               // joint spacing: 7.5% of femur length (at the knee)
let SP_TIBIO = 0.05;                // 5% of tibiotarsus length (at the ankle)
let SP_MT = 0.10;                   // 10% of metatarsus length (at the MTP)

// Neutral hip height = femur + tibiotarsus + metatarsus (joint-centre to joint-centre, gaps
// included) + PES_DROP. Solved for the absolute femur length F:
let LEG_REL = (1.0 + SP_FEMUR) + (1.0 + SP_TIBIO) * TIBIA_REL + (1.0 + SP_MT) * MT_REL;
let F = (HIP_HEIGHT - PES_DROP) / LEG_REL;       // femur bone length = 0.15644 m
let LF = (1.0 + SP_FEMUR) * F;                   // hip -> knee joint centres   0.16817 m
let LT = (1.0 + SP_TIBIO) * TIBIA_REL * F;       // knee -> ankle               0.20369 m
let LM = (1.0 + SP_MT) * MT_REL * F;             // ankle -> MTP                0.12046 m
let D3 = DIGIT3_REL * F;                         // digit III, MTP -> tip       0.09386 m
let HIP_Z = 0.29 * F;                            // half the distance between the hip centres (assumption)
// Hip abduction of the swing leg and of the neutral pose (Fig. 8 estimate, README). The stance
// leg's abduction is solved per posture so that digit III is on the body midline (below).
let HIP_ABDUCTION = param("hip_abduction", #{ nominal: 15.0, lo: 0.0, hi: 20.0, unit: "deg",
    source: "assumption (README): swing-leg and neutral hip abduction, estimated from Fig. 8" });
// Where the stance foot is put: the GRF point's lateral distance from the body midline.
let FOOT_LATERAL = param("foot_lateral_offset", #{ nominal: 0.0, lo: 0.0, hi: 0.045, unit: "m",
    source: "Bishop et al. 2021 'digit III close to the body midline' (0 m); hi = under the hip joint (0.29 F, assumption)" });
// Scale of the two ankle wrap cylinders' radii (0.10 F and 0.07 F): the ankle extensors' moment
// arms, which the paper does not give.
let ANKLE_WRAP = param("ankle_wrap_scale", #{ nominal: 1.0, lo: 0.7, hi: 1.3, unit: "1",
    source: "assumption (README): ±30 % of the wrap radii behind the ankle" });
// Where along digit III the GRF acts.
let GRF_ALONG_D3 = param("grf_along_digit3", #{ nominal: 0.40, lo: 0.25, hi: 0.55, unit: "1",
    source: "Bishop et al. 2021 'approximately 40% of the way along digit III'; range assumption" });

// ---------------------------------------------------------------------------------------------
// 3. Mass properties from lofted elliptical hoops (a simple stand-in for the Allen et al. 2009
//    hoop method the paper used), integrated exactly by the engine's `hoops` verb. A loft is a
//    list of stations [s, a, b, c1, c2] along a body axis ("x" or "y"): s position on the axis,
//    a and b the semi-axes of the elliptical hoop in the two other directions (for "x": a along
//    y, b along z; for "y": a along x, b along z), c1, c2 the hoop centre in those directions.
//    Between stations everything is linear. An ellipsoid is [s, l, a, b, c1, c2]: centre at
//    station s (offset c1, c2), semi-axes l along the axis, a and b.
// ---------------------------------------------------------------------------------------------
// Mirror stations to the left side (z -> -z: c2 is the z offset for both axes "x" and "y").
fn left(stations) {
    stations.map(|r| [r[0], r[1], r[2], r[3], -r[4]])
}

// ---- pelvis = trunk + neck + head + tail + forelimbs (locked), frame origin midway between the
// hip joint centres. Dimensions in femur lengths F (Table 1: skull 1.21, neck 1.96, dorsal series
// 2.50, sacrum 0.80, humerus 0.58, ulna 0.44); cross-sections are assumptions (README).
let trunk = [
    [-0.45 * F, 0.38 * F, 0.25 * F,  0.13 * F, 0.0],    // caudal end of the sacrum
    [ 0.35 * F, 0.62 * F, 0.40 * F, -0.02 * F, 0.0],    // cranial end of the sacrum
    [ 1.00 * F, 0.70 * F, 0.45 * F, -0.12 * F, 0.0],    // deepest: pubic boot / belly
    [ 2.00 * F, 0.50 * F, 0.34 * F, -0.06 * F, 0.0],
    [ 2.85 * F, 0.32 * F, 0.22 * F,  0.06 * F, 0.0],    // first dorsal / pectoral girdle
];
let neck_rise = 25.0;                                    // deg above horizontal (assumption)
let nx = 1.96 * F * cos(neck_rise * PI() / 180.0);
let ny = 1.96 * F * sin(neck_rise * PI() / 180.0);
let neck = [
    [2.85 * F,      0.22 * F, 0.18 * F, 0.06 * F,      0.0],
    [2.85 * F + nx, 0.13 * F, 0.11 * F, 0.06 * F + ny, 0.0],
];
let head = [2.85 * F + nx + 0.50 * F, 0.605 * F, 0.22 * F, 0.16 * F, 0.06 * F + ny, 0.0];
let tail = [
    [-0.45 * F, 0.38 * F, 0.25 * F, 0.13 * F, 0.0],
    [-1.50 * F, 0.38 * F, 0.25 * F, 0.14 * F, 0.0],     // CFL region ("transition zone")
    [-3.00 * F, 0.24 * F, 0.15 * F, 0.18 * F, 0.0],
    [-4.50 * F, 0.12 * F, 0.08 * F, 0.18 * F, 0.0],
    [-5.95 * F, 0.03 * F, 0.02 * F, 0.18 * F, 0.0],     // composite tail: ~5.5 F (assumption)
];
// Relative densities: trunk 0.85 (lungs, air sacs), the rest 1.0. One scale factor then gives
// the pelvis body its mass: 13.1 kg minus the two 1.14 kg hindlimbs.
let axial = [
    #{ label: "trunk", axis: "x", stations: trunk, density: 0.85 },
    #{ label: "neck", axis: "x", stations: neck, density: 1.0 },
    #{ label: "head", axis: "x", ellipsoid: head, density: 1.0 },
    #{ label: "tail", axis: "x", stations: tail, density: 1.0 },
];
for side in [1.0, -1.0] {
    // humerus hanging down from the shoulder, forearm + manus forward (90 deg elbow, per the paper)
    axial.push(#{ label: "humerus", axis: "y", density: 1.0, stations: [
        [-0.25 * F, 0.10 * F, 0.09 * F, 2.60 * F, side * 0.30 * F],
        [-0.83 * F, 0.06 * F, 0.05 * F, 2.60 * F, side * 0.30 * F],
    ] });
    axial.push(#{ label: "forearm", axis: "x", density: 1.0, stations: [
        [2.60 * F, 0.055 * F, 0.05 * F, -0.83 * F, side * 0.30 * F],
        [3.34 * F, 0.03 * F, 0.02 * F, -0.83 * F, side * 0.30 * F],   // ulna 0.44 F + manus 0.30 F
    ] });
}
let PELVIS_MASS = BODY_MASS - 2.0 * LIMB_MASS;   // 10.82 kg
let pelvis_mp = hoops(#{ label: "pelvis", parts: axial, mass: PELVIS_MASS });

// ---- hindlimb segments (frames at the proximal joint centre, segment along -y; pes along +x)
let thigh = [
    [ 0.05 * F, 0.33 * F, 0.29 * F, -0.02 * F, 0.02 * F],
    [-0.45 * F, 0.28 * F, 0.24 * F, -0.02 * F, 0.02 * F],
    [-LF,       0.12 * F, 0.11 * F,  0.00 * F, 0.0],
];
let shank = [
    [ 0.00,      0.20 * F, 0.17 * F, -0.02 * F, 0.0],
    [-0.40 * LT, 0.15 * F, 0.12 * F, -0.03 * F, 0.0],
    [-LT,        0.06 * F, 0.06 * F,  0.00,     0.0],
];
let metatarsus = [
    [ 0.00, 0.085 * F, 0.085 * F, 0.0, 0.0],
    [-LM,   0.065 * F, 0.075 * F, 0.0, 0.0],
];
let pes = [                                   // a_y = PES_DROP: the sole is y = -PES_DROP
    [-0.08 * F, PES_DROP * 0.8, 0.10 * F, 0.0, 0.0],
    [ 0.30 * D3, PES_DROP,      0.20 * F, 0.0, 0.0],     // digits II-IV spread
    [ D3,       PES_DROP * 0.5, 0.06 * F, 0.0, 0.0],
];
// One density for the whole limb, set so that femur + tibiotarsus + metatarsus + pes = 1.14 kg.
let limb_v = hoop_volume(#{ axis: "y", stations: thigh }) + hoop_volume(#{ axis: "y", stations: shank })
    + hoop_volume(#{ axis: "y", stations: metatarsus }) + hoop_volume(#{ axis: "x", stations: pes });
let rho_limb = LIMB_MASS / limb_v;

// ---------------------------------------------------------------------------------------------
// 4. Bodies
// ---------------------------------------------------------------------------------------------
body("pelvis", #{ mass_properties: pelvis_mp });
for side in ["r", "l"] {
    let st = #{ femur: thigh, tibiotarsus: shank, metatarsus: metatarsus, pes: pes };
    if side == "l" { for k in st.keys() { st[k] = left(st[k]); } }
    for seg in ["femur", "tibiotarsus", "metatarsus", "pes"] {
        let axis = if seg == "pes" { "x" } else { "y" };
        body(side + "_" + seg, #{ mass_properties: hoops(#{ label: side + "_" + seg, axis: axis,
            stations: st[seg], density: rho_limb }) });
    }
}

// ---------------------------------------------------------------------------------------------
// 5. Joints. Ranges: README ("Joint ranges"); the paper's Fig. 3 values are not printed.
// ---------------------------------------------------------------------------------------------
// Free joint: body-fixed rotations about x (list), y (rotation), z (tilt), then translations
// along ground x, y, z. pelvis_ty default = neutral hip height (pes sole on y = 0 when every
// other coordinate is 0).
joint("ground_pelvis", #{
    type: "free", parent: "ground", child: "pelvis",
    coordinates: [
        #{ name: "pelvis_list",     range_deg: [-90.0, 90.0], default_deg: 0.0 },
        #{ name: "pelvis_rotation", range_deg: [-90.0, 90.0], default_deg: 0.0 },
        #{ name: "pelvis_tilt",     range_deg: [-90.0, 90.0], default_deg: 0.0 },
        #{ name: "pelvis_tx", range: [-10.0, 10.0], "default": 0.0 },
        #{ name: "pelvis_ty", range: [-1.0, 2.0],   "default": HIP_HEIGHT },
        #{ name: "pelvis_tz", range: [-10.0, 10.0], "default": 0.0 },
    ],
});

for side in ["r", "l"] {
    let sz = if side == "r" { 1.0 } else { -1.0 };
    // jcs = z (flexion) - y' (abduction) - x'' (long-axis rotation). The joint frame is the body
    // frame turned about z so that its x axis is the femoral long axis (+y_body right, -y_body
    // left) and its y axis is -x_body (right) / +x_body (left): then on both sides positive
    // abduction moves the knee laterally and positive rotation is internal (medial) rotation.
    let hip_frame = [0.0, 0.0, sz * 90.0];
    joint(side + "_hip", #{
        type: "jcs", parent: "pelvis", child: side + "_femur",
        parent_frame: #{ translation: [0.0, 0.0, sz * HIP_Z], orientation_deg: hip_frame },
        child_frame: #{ orientation_deg: hip_frame },
        coordinates: [
            #{ name: side + "_hip_flexion",   range_deg: [-40.0, 100.0], default_deg: 0.0 },
            #{ name: side + "_hip_abduction", range_deg: [-20.0, 60.0],  default_deg: HIP_ABDUCTION },
            #{ name: side + "_hip_rotation",  range_deg: [-45.0, 45.0],  default_deg: 0.0 },
        ],
    });
    joint(side + "_knee", #{
        type: "pin", parent: side + "_femur", child: side + "_tibiotarsus",
        parent_frame: #{ translation: [0.0, -LF, 0.0] },
        coordinates: [#{ name: side + "_knee_flexion", range_deg: [-150.0, 0.0], default_deg: 0.0 }],
    });
    joint(side + "_ankle", #{
        type: "pin", parent: side + "_tibiotarsus", child: side + "_metatarsus",
        parent_frame: #{ translation: [0.0, -LT, 0.0] },
        coordinates: [#{ name: side + "_ankle_flexion", range_deg: [0.0, 125.0], default_deg: 0.0 }],
    });
    joint(side + "_mtp", #{
        type: "pin", parent: side + "_metatarsus", child: side + "_pes",
        parent_frame: #{ translation: [0.0, -LM, 0.0] },
        coordinates: [#{ name: side + "_mtp_flexion", range_deg: [-130.0, 45.0], default_deg: 0.0 }],
    });
}

// ---------------------------------------------------------------------------------------------
// 6. Wrapping surfaces (Fig. 6). Positions in femur lengths F.
// ---------------------------------------------------------------------------------------------
// 6A: cylinder guiding CFL round the hip (pelvis, axis mediolateral, at the hip centre).
wrap_surface("r_CFL_hip", #{ body: "pelvis", shape: "cylinder", radius: 0.20 * F, length: 0.6 * F,
    translation: [0.0, 0.0, HIP_Z], side: "-y" });   // CFL passes ventral to the hip axis
// 6B: sphere guiding IFE over the supra-acetabular crest and the hip.
wrap_surface("r_IFE_hip", #{ body: "pelvis", shape: "sphere", radius: 0.12 * F,
    translation: [0.0, 0.0, HIP_Z] });
// 6C: cylinder over the distal femoral condyles guiding IT3, AMB (and the other cnemial-crest
// muscles) over the front of the knee.
wrap_surface("r_knee_extensors", #{ body: "r_femur", shape: "cylinder", radius: 0.10 * F, length: 0.5 * F,
    translation: [0.0, -LF, 0.0], side: "+x" });
// 6D: nested cylinders behind the ankle: outer for GL, GM (and FL), inner for FHL (and FDL).
wrap_surface("r_ankle_outer", #{ body: "r_tibiotarsus", shape: "cylinder", radius: 0.10 * F * ANKLE_WRAP, length: 0.5 * F,
    translation: [0.0, -LT, 0.0], side: "-x" });
wrap_surface("r_ankle_inner", #{ body: "r_tibiotarsus", shape: "cylinder", radius: 0.07 * F * ANKLE_WRAP, length: 0.5 * F,
    translation: [0.0, -LT, 0.0], side: "-x" });

// ---------------------------------------------------------------------------------------------
// 7. The 33 MTUs of the right leg (Table 2 attachments, Table 3 names and groups)
// ---------------------------------------------------------------------------------------------
// P(body, [x, y, z] in femur lengths F, F): a path point in the body frame (m).
fn P(b, v, f) { #{ body: b, at: [v[0] * f, v[1] * f, v[2] * f] } }

// Right-side landmark conventions (F units): pelvis frame origin midway between the hips, right
// acetabulum at z = 0.29; femur/tibiotarsus/metatarsus frames at their proximal joint centres
// with the knee at y = -1.075, ankle at y = -1.302 (tibiotarsus), MTP at y = -0.77 (metatarsus);
// pes frame at the MTP centre, digit III along +x (tip at x = 0.60), sole at y = -0.038.
let LO = #{     // Table 3 variant 4 optimal fibre length lo (m)
    IT1: 0.205, IT2a: 0.121, IT2p: 0.126, IT3: 0.128, AMB: 0.066, FMTE: 0.039, FMTI: 0.033,
    PIFI1: 0.029, PIFI2: 0.047, PIFE1: 0.115, PIFE2: 0.052, PIFE3: 0.013, IFE: 0.032,
    ITCa: 0.026, ITCp: 0.024, ILFB: 0.164, FTE: 0.154, FTI1: 0.052, FTI3: 0.068, ADD1: 0.059,
    ADD2: 0.081, CFL: 0.123, CFB: 0.042, ISTR: 0.025, GL: 0.085, GM: 0.117, FDL: 0.048,
    FHL: 0.043, FL: 0.032, FB: 0.013, EDL: 0.122, TA: 0.064, EHL: 0.025 };
let LTS = #{    // tendon slack length (m): L_MTU(variant-4 rest pose) - lo, >= 0.005 (README)
    IT1: 0.030, IT2a: 0.129, IT2p: 0.146, IT3: 0.161, AMB: 0.109, FMTE: 0.086, FMTI: 0.092,
    PIFI1: 0.011, PIFI2: 0.055, IFE: 0.033, ITCa: 0.030, ITCp: 0.026, PIFE1: 0.015, PIFE2: 0.067,
    PIFE3: 0.058, ISTR: 0.057, ADD1: 0.060, ADD2: 0.049, CFL: 0.145, CFB: 0.059, ILFB: 0.073,
    FTE: 0.066, FTI1: 0.126, FTI3: 0.109, GL: 0.165, GM: 0.130, FDL: 0.376, FHL: 0.315,
    FL: 0.158, FB: 0.098, TA: 0.104, EDL: 0.267, EHL: 0.122 };
let FMAX_V1 = 2.0 * BW;     // Table 3 variant 1: 2 BW = 257.02 N for every MTU

fn mtu(name, unit_of, group, inference, points, wraps, lo, lts, fmax) {
    let opts = #{
        points: points, wraps: wraps, fmax: fmax,
        optimal_fibre_length: lo, tendon_slack_length: lts, pennation_deg: 0.0,
        group: group, inference: inference,
        provenance: #{
            fmax: "Bishop et al. 2021 Table 3 variant 1: 2 BW = 2 x 13.1 kg x 9.81 m/s^2 (analysis overrides per variant)",
            optimal_fibre_length: "Bishop et al. 2021 Table 3 variant 4 lo (data-driven, Fig. 7 method)",
            tendon_slack_length: "this model: MTU length at the variant-4 rest pose (hip abd 15, rot 0, other joints mid-ROM) minus lo, rigid tendon, min 5 mm",
        },
    };
    // unit_of only for the subunits of a split muscle (IT2a/IT2p of IT2, ITCa/ITCp of ITC)
    if unit_of != name { opts.unit_of = unit_of; }
    muscle(name, opts);
}

let pel = "pelvis"; let fem = "r_femur"; let tib = "r_tibiotarsus"; let mt = "r_metatarsus"; let ps = "r_pes";

// --- iliotibiales, ambiens, femorotibiales: cnemial crest of the tibia (knee extensors)
mtu("IT1", "IT1", "1", "origin I; insertion I",
    [P(pel, [0.36, 0.36, 0.20], F), P(tib, [0.15, -0.07, 0.01], F)], ["r_knee_extensors"], LO.IT1, LTS.IT1, FMAX_V1);
mtu("IT2a", "IT2", "1", "origin I; insertion I",
    [P(pel, [0.14, 0.40, 0.20], F), P(tib, [0.15, -0.07, 0.02], F)], ["r_knee_extensors"], LO.IT2a, LTS.IT2a, FMAX_V1);
mtu("IT2p", "IT2", "2", "origin I; insertion I",
    [P(pel, [-0.22, 0.38, 0.20], F), P(tib, [0.15, -0.07, 0.03], F)], ["r_knee_extensors"], LO.IT2p, LTS.IT2p, FMAX_V1);
mtu("IT3", "IT3", "2", "origin I; insertion I",
    [P(pel, [-0.48, 0.30, 0.20], F), P(fem, [0.12, -0.97, 0.04], F), P(tib, [0.15, -0.07, 0.04], F)],
    ["r_knee_extensors"], LO.IT3, LTS.IT3, FMAX_V1);
mtu("AMB", "AMB", "1", "origin I; insertion I (secondary tendon I')",
    [P(pel, [0.20, -0.12, 0.27], F), P(fem, [0.10, -0.60, -0.04], F), P(fem, [0.12, -0.97, -0.02], F), P(tib, [0.14, -0.09, 0.0], F)],
    ["r_knee_extensors"], LO.AMB, LTS.AMB, FMAX_V1);
mtu("FMTE", "FMTE", "3", "origin I (lateral shaft); II (craniomedial scar); insertion I",
    [P(fem, [0.04, -0.50, 0.07], F), P(tib, [0.14, -0.08, 0.02], F)], ["r_knee_extensors"], LO.FMTE, LTS.FMTE, FMAX_V1);
mtu("FMTI", "FMTI", "3", "origin I; insertion I",
    [P(fem, [0.04, -0.50, -0.07], F), P(tib, [0.14, -0.08, -0.01], F)], ["r_knee_extensors"], LO.FMTI, LTS.FMTI, FMAX_V1);

// --- deep dorsal hip muscles
mtu("PIFI1", "PIFI1", "4", "origin II; insertion II",
    [P(pel, [0.20, -0.06, 0.16], F), P(fem, [0.03, -0.32, -0.06], F)], [], LO.PIFI1, LTS.PIFI1, FMAX_V1);
mtu("PIFI2", "PIFI2", "1", "origin III; insertion (level not printed)",
    [P(pel, [0.60, 0.26, 0.07], F), P(fem, [0.08, -0.07, 0.08], F)], [], LO.PIFI2, LTS.PIFI2, FMAX_V1);
mtu("IFE", "IFE", "4", "origin II; insertion III",
    [P(pel, [-0.04, 0.24, 0.26], F), P(fem, [0.01, -0.17, 0.11], F)], ["r_IFE_hip"], LO.IFE, LTS.IFE, FMAX_V1);
mtu("ITCa", "ITC", "4", "origin II; insertion II",
    [P(pel, [0.34, 0.16, 0.24], F), P(fem, [0.07, -0.12, 0.10], F)], [], LO.ITCa, LTS.ITCa, FMAX_V1);
mtu("ITCp", "ITC", "4", "origin II; insertion II",
    [P(pel, [0.18, 0.20, 0.25], F), P(fem, [0.06, -0.13, 0.10], F)], [], LO.ITCp, LTS.ITCp, FMAX_V1);

// --- puboischiofemorales externi, ischiotrochantericus, adductors (ventral hip muscles)
mtu("PIFE1", "PIFE1", "4", "origin I; insertion I",
    [P(pel, [0.40, -0.65, 0.08], F), P(fem, [-0.02, -0.04, 0.13], F)], [], LO.PIFE1, LTS.PIFE1, FMAX_V1);
mtu("PIFE2", "PIFE2", "4", "origin I; insertion I",
    [P(pel, [0.30, -0.62, 0.07], F), P(fem, [-0.02, -0.05, 0.13], F)], [], LO.PIFE2, LTS.PIFE2, FMAX_V1);
mtu("PIFE3", "PIFE3", "4", "origin I; insertion I",
    [P(pel, [-0.28, -0.24, 0.12], F), P(fem, [-0.03, -0.05, 0.13], F)], [], LO.PIFE3, LTS.PIFE3, FMAX_V1);
mtu("ISTR", "ISTR", "5", "origin I; insertion I",
    [P(pel, [-0.28, -0.30, 0.05], F), P(fem, [-0.03, -0.13, 0.11], F)], [], LO.ISTR, LTS.ISTR, FMAX_V1);
mtu("ADD1", "ADD1", "2", "origin I; insertion I",
    [P(pel, [-0.22, -0.30, 0.10], F), P(fem, [-0.06, -0.78, -0.05], F)], [], LO.ADD1, LTS.ADD1, FMAX_V1);
mtu("ADD2", "ADD2", "2", "origin I; insertion I",
    [P(pel, [-0.38, -0.42, 0.08], F), P(fem, [-0.06, -0.72, 0.05], F)], [], LO.ADD2, LTS.ADD2, FMAX_V1);

// --- caudofemorales
mtu("CFL", "CFL", "2", "origin I; insertion I",
    [P(pel, [-1.50, 0.12, 0.08], F), P(fem, [-0.08, -0.38, -0.02], F)], ["r_CFL_hip"], LO.CFL, LTS.CFL, FMAX_V1);
mtu("CFB", "CFB", "2", "origin I; insertion I",
    [P(pel, [-0.40, 0.05, 0.19], F), P(fem, [-0.07, -0.33, 0.01], F)], [], LO.CFB, LTS.CFB, FMAX_V1);

// --- flexor cruris group (hip extensors / knee flexors), via points behind the distal femur
mtu("ILFB", "ILFB", "2", "origin I; insertion I",
    [P(pel, [-0.30, 0.20, 0.24], F), P(fem, [-0.05, -0.86, 0.09], F), P(tib, [-0.01, -0.24, 0.08], F)],
    [], LO.ILFB, LTS.ILFB, FMAX_V1);
mtu("FTE", "FTE", "5", "origin I'; insertion I'",
    [P(pel, [-0.52, 0.06, 0.22], F), P(fem, [-0.10, -0.88, 0.01], F), P(tib, [-0.07, -0.13, 0.0], F)],
    [], LO.FTE, LTS.FTE, FMAX_V1);
mtu("FTI1", "FTI1", "5", "origin III; insertion I'",
    [P(pel, [-0.48, -0.52, 0.07], F), P(fem, [-0.09, -0.88, -0.06], F), P(tib, [-0.06, -0.13, -0.05], F)],
    [], LO.FTI1, LTS.FTI1, FMAX_V1);
mtu("FTI3", "FTI3", "5", "origin III; insertion I",
    [P(pel, [-0.30, -0.15, 0.16], F), P(fem, [-0.09, -0.86, -0.03], F), P(tib, [-0.07, -0.12, -0.02], F)],
    [], LO.FTI3, LTS.FTI3, FMAX_V1);

// --- crural muscles crossing the ankle (6D: gastrocnemii round the outer cylinder, deep digital
// flexors round the inner one)
mtu("GL", "GL", "6", "origin I; insertion I",
    [P(fem, [-0.08, -1.00, 0.06], F), P(tib, [-0.10, -1.10, 0.03], F), P(mt, [-0.05, -0.24, 0.02], F)],
    [#{ surface: "r_ankle_outer", range: [2, 3] }], LO.GL, LTS.GL, FMAX_V1);
mtu("GM", "GM", "6", "origin I; insertion I",
    [P(tib, [0.10, -0.10, -0.05], F), P(tib, [-0.10, -1.10, -0.02], F), P(mt, [-0.05, -0.24, -0.02], F)],
    [#{ surface: "r_ankle_outer", range: [2, 3] }], LO.GM, LTS.GM, FMAX_V1);
mtu("FDL", "FDL", "6", "origin I (femoral, tibial and fibular heads; femoral head used); insertion I",
    [P(fem, [-0.07, -0.96, 0.04], F), P(tib, [-0.07, -1.12, 0.01], F), P(mt, [-0.05, -0.30, 0.0], F),
     P(mt, [-0.05, -0.72, 0.0], F), P(ps, [-0.06, -0.03, 0.0], F), P(ps, [0.15, -0.03, 0.0], F), P(ps, [0.55, -0.02, 0.0], F)],
    [#{ surface: "r_ankle_inner", range: [2, 3] }], LO.FDL, LTS.FDL, FMAX_V1);
mtu("FHL", "FHL", "6", "origin I (with FDL); insertion I",
    [P(fem, [-0.06, -0.98, 0.02], F), P(tib, [-0.07, -1.12, -0.01], F), P(mt, [-0.05, -0.30, -0.02], F),
     P(mt, [-0.045, -0.72, -0.04], F), P(ps, [-0.05, -0.03, -0.06], F), P(ps, [0.10, -0.02, -0.15], F)],
    [#{ surface: "r_ankle_inner", range: [2, 3] }], LO.FHL, LTS.FHL, FMAX_V1);
mtu("FL", "FL", "6", "origin I; insertion I",
    [P(tib, [0.0, -0.36, 0.07], F), P(tib, [-0.06, -1.15, 0.06], F), P(mt, [-0.04, -0.14, 0.05], F)],
    [#{ surface: "r_ankle_outer", range: [2, 3] }], LO.FL, LTS.FL, FMAX_V1);
mtu("FB", "FB", "7", "origin V (as printed); insertion II",
    [P(tib, [0.03, -0.60, 0.06], F), P(tib, [0.05, -1.20, 0.06], F), P(mt, [0.03, -0.07, 0.05], F)],
    [], LO.FB, LTS.FB, FMAX_V1);

// --- extensors in front of the ankle (ankle flexors)
mtu("TA", "TA", "7", "origin III; insertion II",
    [P(tib, [0.07, -0.24, -0.03], F), P(tib, [0.07, -1.20, 0.0], F), P(mt, [0.05, -0.10, 0.0], F)],
    [], LO.TA, LTS.TA, FMAX_V1);
mtu("EDL", "EDL", "7", "origin II; insertion I",
    [P(fem, [0.07, -1.00, 0.05], F), P(tib, [0.08, -0.20, 0.03], F), P(tib, [0.07, -1.20, 0.02], F),
     P(mt, [0.05, -0.40, 0.01], F), P(mt, [0.05, -0.72, 0.01], F), P(ps, [0.12, 0.03, 0.0], F), P(ps, [0.45, 0.025, 0.0], F)],
    [], LO.EDL, LTS.EDL, FMAX_V1);
mtu("EHL", "EHL", "7", "origin I; insertion I",
    [P(tib, [0.04, -1.15, 0.05], F), P(tib, [0.07, -1.22, 0.0], F), P(mt, [0.04, -0.45, -0.02], F),
     P(mt, [0.04, -0.72, -0.04], F), P(ps, [0.08, 0.01, -0.15], F)],
    [], LO.EHL, LTS.EHL, FMAX_V1);

// ---------------------------------------------------------------------------------------------
// 8. Postures and the GRF point (read by the analysis; no posture function is called here)
// ---------------------------------------------------------------------------------------------
// POSTURES (deg): upright: r_knee_flexion=-30, r_ankle_flexion=40, r_mtp_flexion=-25; semi_crouched: r_knee_flexion=-55, r_ankle_flexion=60, r_mtp_flexion=-31; crouched: r_knee_flexion=-80, r_ankle_flexion=85, r_mtp_flexion=-42; swing leg (all postures): l_hip_flexion=35, l_knee_flexion=-90, l_ankle_flexion=100, l_mtp_flexion=-60
// (Not read by the analysis: the hip flexion that puts the GRF point under the whole-body COM
// with the pelvis level and the pes flat is about 15 / 26 / 37 deg for upright / semi-crouched /
// crouched, and r_mtp_flexion above = -(hip + knee + ankle), i.e. a flat pes; see README.)
// GRF_POINT r_pes: [0.03754, -0.006, 0.0]
// Strength variants 2-4 of Table 3 (Fmax in body weights per MTU), transcribed from
// data/table3_fmax.csv (the test tests/coelophysis_study.rs checks they agree).
const FMAX_BW_V2 = #{ IT1: 1.5, IT2a: 1.5, IT2p: 3.0, IT3: 3.0, AMB: 1.5, FMTE: 2.0, FMTI: 2.0, PIFI1: 1.0, PIFI2: 1.5, PIFE1: 1.0, PIFE2: 1.0, PIFE3: 1.0, IFE: 1.0, ITCa: 1.0, ITCp: 1.0, ILFB: 3.0, FTE: 1.0, FTI1: 1.0, FTI3: 1.0, ADD1: 3.0, ADD2: 3.0, CFL: 3.0, CFB: 3.0, ISTR: 1.0, GL: 3.0, GM: 3.0, FDL: 3.0, FHL: 3.0, FL: 3.0, FB: 1.5, EDL: 1.5, TA: 1.5, EHL: 1.5 };
const FMAX_BW_V3 = #{ IT1: 0.98, IT2a: 0.757, IT2p: 1.046, IT3: 2.349, AMB: 1.365, FMTE: 3.517, FMTI: 3.565, PIFI1: 2.872, PIFI2: 3.109, PIFE1: 2.798, PIFE2: 2.903, PIFE3: 7.733, IFE: 20.954, ITCa: 2.805, ITCp: 4.109, ILFB: 1.594, FTE: 1.274, FTI1: 0.838, FTI3: 1.52, ADD1: 4.782, ADD2: 1.933, CFL: 2.779, CFB: 3.515, ISTR: 12.294, GL: 2.509, GM: 2.612, FDL: 0.863, FHL: 1.381, FL: 4.103, FB: 13.987, EDL: 0.642, TA: 2.296, EHL: 5.991 };
const FMAX_BW_V4 = #{ IT1: 0.437, IT2a: 1.321, IT2p: 1.266, IT3: 1.245, AMB: 0.451, FMTE: 2.268, FMTI: 2.412, PIFI1: 0.767, PIFI2: 1.12, PIFE1: 0.248, PIFE2: 1.069, PIFE3: 4.12, IFE: 2.233, ITCa: 2.673, ITCp: 2.97, ILFB: 1.095, FTE: 0.711, FTI1: 0.51, FTI3: 0.385, ADD1: 0.547, ADD2: 0.4, CFL: 1.6, CFB: 4.703, ISTR: 0.539, GL: 1.349, GM: 1.227, FDL: 0.624, FHL: 0.296, FL: 3.017, FB: 7.606, EDL: 0.182, TA: 0.974, EHL: 0.899 };

// ---------------------------------------------------------------------------------------------
// 9. The study: 3 postures x 4 strength variants, each solved for the maximal vertical GRF
// ---------------------------------------------------------------------------------------------
// The GRF acts ~40% along digit III, on the sole (Bishop et al. 2021, "Simulation").
ground_contact(#{ body: "r_pes", at: [GRF_ALONG_D3 * D3, -PES_DROP, 0.0] });

// Stance-leg knee/ankle/MTP angles per posture (Fig. 8, estimated; README), the swing leg in the
// same pose each time; r_hip_flexion is then solved so the GRF point is under the whole-body COM
// ("directly underneath the whole-body COM in the sagittal plane") and r_hip_abduction so that
// it is on the body midline ("with digit III close to the body midline"; Bishop et al. 2021).
let swing = #{ l_hip_flexion: 35.0, l_knee_flexion: -90.0, l_ankle_flexion: 100.0, l_mtp_flexion: -60.0 };
for p in [["upright", -30.0, 40.0, -25.0], ["semi_crouched", -55.0, 60.0, -31.0],
          ["crouched", -80.0, 85.0, -42.0]] {
    let deg = swing;
    deg.r_knee_flexion = p[1];
    deg.r_ankle_flexion = p[2];
    deg.r_mtp_flexion = p[3];
    pose(p[0], #{ deg: deg, balance: "r_hip_flexion", midline: "r_hip_abduction",
        midline_offset: FOOT_LATERAL });
}

// Residuals on the pelvis, unbounded reserves on the swing leg ("infinitely strong"), and the
// MTP reserve bounded by BW x neutral hip height = 64.04 N m ("a constant maximum output"), set
// up as OpenSim does: optimal force 64.04 N m, control in [-1, 1], cost (tau/64.04)^2.
for c in ["pelvis_tilt", "pelvis_list", "pelvis_rotation", "pelvis_tx", "pelvis_ty", "pelvis_tz",
          "l_hip_flexion", "l_hip_abduction", "l_hip_rotation", "l_knee_flexion", "l_ankle_flexion",
          "l_mtp_flexion"] {
    reserve(c);
}
reserve("r_mtp_flexion", #{ bound: 64.04 });

// How strong the hip abductors and rotators (Table 3 group 4) are decides whether digit III can
// stay on the midline (README); a scale on their Fmax in every variant shows what it would take.
let ABDUCTOR_SCALE = param("hip_abductor_strength_scale", #{ nominal: 1.0, lo: 0.5, hi: 4.0, unit: "1",
    source: "assumption: scales the Fmax of Table 3 group 4 (PIFI1, IFE, ITCa, ITCp, PIFE1-3) in every variant" });
let ABDUCTORS = #{ "4": ABDUCTOR_SCALE };                 // muscle group -> Fmax factor
strength("1", #{ fmax_bw: 2.0, scale_groups: ABDUCTORS });                  // constant 2 BW
strength("2", #{ fmax_bw_by_muscle: FMAX_BW_V2, scale_groups: ABDUCTORS }); // by functional group
strength("3", #{ fmax_bw_by_muscle: FMAX_BW_V3, scale_groups: ABDUCTORS }); // Sellers-style
strength("4", #{ fmax_bw_by_muscle: FMAX_BW_V4, scale_groups: ABDUCTORS }); // data-driven
// Variant 3 computed on this model: Table 3's variant-3 muscle masses (11.25 % of body mass in
// Sellers et al. 2017's proportions, model-independent) with ℓo = this model's own MTU
// excursions (mtu_excursions below) instead of the paper's; Fmax = m σ/(ρ ℓo) in the engine.
// Transcribed from data/table3_fmax.csv (v3_mass_g / 1000; tests/coelophysis_study.rs checks).
const TABLE3_V3_MASS_KG = #{ IT1: 0.050329, IT2a: 0.025164, IT2p: 0.025164, IT3: 0.064907, AMB: 0.050329, FMTE: 0.059006, FMTI: 0.059006, PIFI1: 0.041651, PIFI2: 0.041651, PIFE1: 0.041651, PIFE2: 0.041651, PIFE3: 0.041651, IFE: 0.041651, ITCa: 0.020826, ITCp: 0.020826, ILFB: 0.066642, FTE: 0.066642, FTI1: 0.066642, FTI3: 0.066642, ADD1: 0.070807, ADD2: 0.070807, CFL: 0.070807, CFB: 0.070807, ISTR: 0.070807, GL: 0.046858, GM: 0.031239, FDL: 0.01909, FHL: 0.01909, FL: 0.031239, FB: 0.020826, EDL: 0.019958, TA: 0.020826, EHL: 0.019958 };
strength("3_this_model", #{ sellers_mass_kg_by_muscle: TABLE3_V3_MASS_KG, scale_groups: ABDUCTORS });

// MTU excursions across the ROM (strength variant 3's rule: hip abduction 15 deg, long-axis
// rotation 0 deg, every flexion coordinate of the stance leg over its range), reported beside
// Table 3's variant-3 optimal fibre lengths, which are the excursions of the paper's model.
const TABLE3_V3_LO_M = #{ IT1: 0.113, IT2a: 0.073, IT2p: 0.053, IT3: 0.061, AMB: 0.081, FMTE: 0.037, FMTI: 0.036, PIFI1: 0.032, PIFI2: 0.029, PIFE1: 0.033, PIFE2: 0.032, PIFE3: 0.012, IFE: 0.004, ITCa: 0.016, ITCp: 0.011, ILFB: 0.092, FTE: 0.115, FTI1: 0.175, FTI3: 0.096, ADD1: 0.033, ADD2: 0.081, CFL: 0.056, CFB: 0.044, ISTR: 0.013, GL: 0.041, GM: 0.026, FDL: 0.049, FHL: 0.03, FL: 0.017, FB: 0.003, EDL: 0.068, TA: 0.02, EHL: 0.007 };
mtu_excursions(#{
    fixed_deg: #{ r_hip_abduction: 15.0, r_hip_rotation: 0.0 },
    sweep: ["r_hip_flexion", "r_knee_flexion", "r_ankle_flexion", "r_mtp_flexion"],
    samples: 9,
    reference_m: TABLE3_V3_LO_M,
});

max_load_study(#{
    hip_height: HIP_HEIGHT,
    gravity: G,
    extensors: #{ hip: "r_hip_flexion", knee: "r_knee_flexion", ankle: "r_ankle_flexion" },
    // The means the paper plotted (Fig. 10B) are over anatomical groups: Table 3's functional
    // groups 2 (hip extensors), 3 (knee extensors) and 6 (ankle extensors).
    extensor_groups: #{ hip: ["2"], knee: ["3"], ankle: ["6"] },
    mtp: "r_mtp_flexion",
});
