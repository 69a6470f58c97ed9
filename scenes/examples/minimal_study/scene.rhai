// The smallest complete maximal-load study: a pelvis on a free joint and one leg
// (femur, tibia, pes), three muscles, a wrap sphere at the hip, one posture, one strength
// variant. Quoted in the README; `paleomech run scenes/examples/minimal_study` runs it.
model("minimal_study");
wrap_mode("geodesic");                       // exact shortest paths; "opensim" reproduces OpenSim 4.6, "mujoco" MuJoCo 4.1

let pelvis = body("pelvis", #{ mass: 10.0, com: [0.05, 0.0, 0.0], inertia: [0.1, 0.2, 0.2, 0.0, 0.0, 0.0] });
let femur  = body("femur",  #{ mass: 0.8, com: [0.0, -0.1, 0.0], inertia: [0.003, 0.0003, 0.003, 0.0, 0.0, 0.0] });
let tibia  = body("tibia",  #{ mass: 0.3, com: [0.0, -0.12, 0.0], inertia: [0.0015, 0.0001, 0.0015, 0.0, 0.0, 0.0] });
let pes    = body("pes",    #{ mass: 0.05, com: [0.03, 0.0, 0.0] });
joint("root", #{ type: "free", parent: "ground", child: pelvis, coordinates: [
    #{ name: "pelvis_tilt" }, #{ name: "pelvis_list" }, #{ name: "pelvis_rotation" },
    #{ name: "pelvis_tx", range: [-5.0, 5.0] }, #{ name: "pelvis_ty", range: [-5.0, 5.0], "default": 0.45 },
    #{ name: "pelvis_tz", range: [-5.0, 5.0] }] });
joint("hip", #{ type: "jcs", parent: pelvis, child: femur,          // z-y'-x'': flexion, abduction, LAR
    coordinates: [#{ name: "hip_flexion", range_deg: [-40.0, 100.0] },
                  #{ name: "hip_abduction", range_deg: [-30.0, 60.0] },
                  #{ name: "hip_rotation", range_deg: [-45.0, 45.0] }] });
joint("knee", #{ type: "pin", parent: femur, child: tibia, parent_frame: #{ translation: [0.0, -0.2, 0.0] },
    coordinates: [#{ name: "knee_flexion", range_deg: [-150.0, 0.0] }] });
joint("ankle", #{ type: "pin", parent: tibia, child: pes, parent_frame: #{ translation: [0.0, -0.25, 0.0] },
    coordinates: [#{ name: "ankle_flexion", range_deg: [0.0, 120.0] }] });

wrap_surface("hip_sphere", #{ body: "pelvis", shape: "sphere", radius: 0.02 });
muscle("hip_extensor", #{
    points: [#{ body: "pelvis", at: [-0.08, 0.0, 0.0] }, #{ body: "femur", at: [-0.01, -0.06, 0.0] }],
    wraps: ["hip_sphere"], fmax: 400.0, optimal_fibre_length: 0.05, tendon_slack_length: 0.03,
    group: "2", inference: "I", provenance: #{ fmax: "illustrative" } });
muscle("knee_extensor", #{
    points: [#{ body: "femur", at: [0.02, -0.05, 0.0] }, #{ body: "femur", at: [0.025, -0.19, 0.0] },
             #{ body: "tibia", at: [0.02, -0.03, 0.0] }],
    fmax: 600.0, optimal_fibre_length: 0.06, tendon_slack_length: 0.05 });
muscle("ankle_extensor", #{
    points: [#{ body: "femur", at: [-0.01, -0.19, 0.0] }, #{ body: "tibia", at: [-0.025, -0.24, 0.0] },
             #{ body: "pes", at: [-0.02, 0.0, 0.0] }],
    fmax: 500.0, optimal_fibre_length: 0.04, tendon_slack_length: 0.15 });

// The maximal-load study: where the GRF acts, the posture, reserves and strength.
ground_contact(#{ body: "pes", at: [0.04, -0.005, 0.0] });
pose("crouch", #{ deg: #{ knee_flexion: -50.0, ankle_flexion: 45.0 }, balance: "hip_flexion" });
for c in ["pelvis_tilt", "pelvis_list", "pelvis_rotation", "pelvis_tx", "pelvis_ty", "pelvis_tz",
          "hip_abduction", "hip_rotation"] {
    reserve(c);                                // unbounded (residuals; no muscles for these here)
}
strength("model", #{ model: true });          // or fmax_bw: 2.0, fmax_bw_by_muscle: #{…}, fmax_n_by_muscle: #{…}
strength("2 BW", #{ fmax_bw: 2.0 });
max_load_study(#{ hip_height: 0.45,
    extensors: #{ hip: "hip_flexion", knee: "knee_flexion", ankle: "ankle_flexion" } });
