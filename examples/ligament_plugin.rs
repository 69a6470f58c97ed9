//! Write your own plugin: a passive ligament that adds a torque to the `Loads` stage.
//!
//! Run it: `cargo run --example ligament_plugin`. Its tests run with `cargo test --workspace`.
//!
//! A plugin is a type with a `build` that adds resources and systems to the simulation, each
//! system in the stage set where it belongs ([`MechanicsSystems`]). This one models a passive
//! ligament across one joint as a linear torsional spring that engages past a slack angle
//! (an assumption for illustration, not a published ligament model):
//!
//! ```text
//! τ(q) = −k · (q − q_slack)   for q > q_slack,   0 otherwise        (N·m; k in N·m/rad)
//! ```
//!
//! Its system runs in `MechanicsSystems::Loads` after the engine's `loads_system` and adds τ to
//! [`GeneralisedLoads::fixed`], the external generalised forces that do not scale with the load
//! factor λ. The static-optimisation stage then balances gravity and the GRF at λ together with
//! the ligament, so a study run with the plugin reports a different maximal load: a ligament
//! resisting hip flexion helps the hip extensors hold a flexed hip, so λ* rises by
//! τ / (M g L sin θ) in the one-joint model of the tests (see `ligament_raises_the_maximal_load`).

use bevy_ecs::prelude::*;
use paleomech::engine::ecs::loads_system;
use paleomech::engine::ecs::{GeneralisedLoads, KinematicState, MechanicsSystems, ModelResource};
use paleomech::engine::prelude::*;

/// The ligament: which coordinate it spans, its slack angle (rad) and stiffness (N·m/rad).
#[derive(Resource, Debug, Clone, PartialEq)]
pub struct Ligament {
    /// Coordinate the ligament acts on (rotational).
    pub coordinate: String,
    /// Angle beyond which it is taut (rad).
    pub slack: f64,
    /// Torsional stiffness (N·m/rad), ≥ 0.
    pub stiffness: f64,
}

impl Ligament {
    /// Its torque at coordinate value `q` (rad): −k (q − q_slack) when taut, else 0 (N·m).
    pub fn torque(&self, q: f64) -> f64 {
        if q > self.slack {
            -self.stiffness * (q - self.slack)
        } else {
            0.0
        }
    }
}

/// The plugin: inserts the ligament and its system.
pub struct LigamentPlugin(pub Ligament);

impl Plugin for LigamentPlugin {
    fn build(&self, sim: &mut Sim) {
        sim.world.insert_resource(self.0.clone());
        sim.schedule.add_systems(
            ligament_system
                .after(loads_system)
                .in_set(MechanicsSystems::Loads),
        );
    }
}

/// `MechanicsSystems::Loads`: adds the ligament torque at the current pose to the fixed loads.
fn ligament_system(
    ligament: Res<Ligament>,
    model: Res<ModelResource>,
    state: Res<KinematicState>,
    loads: Option<ResMut<GeneralisedLoads>>,
) {
    let (Some(mut loads), Some(k)) = (loads, model.0.coordinate_index(&ligament.coordinate)) else {
        return;
    };
    if let (Some(q), Some(slot)) = (state.q.get(k), loads.fixed.get_mut(k)) {
        *slot += ligament.torque(*q);
    }
}

/// The one-joint study (trunk, massless 0.5 m leg at 30° hip flexion, one 1000 N hip extensor)
/// whose λ* has a closed form (see the scene's header).
pub const ONE_JOINT: &str = include_str!("../scenes/examples/one_joint/scene.rhai");

/// λ* (BW) of the one-joint study, with `ligament` added as a plugin when given.
pub fn max_load(ligament: Option<Ligament>) -> Result<f64, Box<dyn std::error::Error>> {
    let scene = paleomech::engine::scene::load_scene_source(
        std::path::Path::new("one_joint.rhai"),
        std::path::Path::new("."),
        ONE_JOINT,
    )?;
    let spec = scene.study.clone().ok_or("the scene declares no study")?;
    let mut sim = Sim::new();
    if let Some(l) = ligament {
        sim.add_plugin(LigamentPlugin(l));
    }
    sim.spawn_model(scene.model.clone())?;
    let results = run_study_in(&mut sim, &spec, None)?;
    let c = &results.combinations[0];
    c.max_vertical_grf_bw
        .ok_or_else(|| format!("not solved: {:?}", c.error).into())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let ligament = Ligament {
        coordinate: "hip_flexion".into(),
        slack: 10f64.to_radians(),
        stiffness: 20.0,
    };
    let without = max_load(None)?;
    let with = max_load(Some(ligament.clone()))?;
    println!(
        "one-joint study, hip at 30°: λ* = {without:.4} BW without the ligament, {with:.4} BW \
         with it (τ = {:.3} N·m at 30°)",
        ligament.torque(30f64.to_radians())
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Hip moment of the GRF per unit λ: M g L sin θ; the ligament torque τ < 0 resists
    /// flexion as the extensor does, so λ* grows by |τ| / (M g L sin θ).
    #[test]
    fn ligament_raises_the_maximal_load() {
        let ligament = Ligament {
            coordinate: "hip_flexion".into(),
            slack: 10f64.to_radians(),
            stiffness: 20.0,
        };
        let th = 30f64.to_radians();
        let tau = ligament.torque(th);
        assert!((tau + 20.0 * 20f64.to_radians()).abs() < 1e-12);
        let without = max_load(None).unwrap();
        let with = max_load(Some(ligament)).unwrap();
        let expected = without + tau.abs() / (10.0 * 9.81 * 0.5 * th.sin());
        assert!(
            (with - expected).abs() < 1e-6 * expected,
            "{with} vs {expected} (without {without})"
        );
    }

    /// A slack ligament changes nothing, to the last bit.
    #[test]
    fn slack_ligament_changes_nothing() {
        let slack = Ligament {
            coordinate: "hip_flexion".into(),
            slack: 45f64.to_radians(),
            stiffness: 20.0,
        };
        assert_eq!(max_load(None).unwrap(), max_load(Some(slack)).unwrap());
    }
}
