//! `Sim`: a bare bevy `World` + `Schedule` with the public, chained mechanics system sets, the
//! `Plugin` trait later crates implement, and spawning of a [`Model`].

use bevy_ecs::prelude::*;
use bevy_ecs::schedule::ScheduleLabel;

use crate::model::{self, Model, ModelIssue};

use super::components::*;
use super::plugins::MechanicsPlugins;

/// The stages of one tick, in order. Plugins add systems to these sets.
#[derive(SystemSet, Debug, Clone, PartialEq, Eq, Hash)]
pub enum MechanicsSystems {
    /// Coordinates → body poses and their partials.
    Kinematics,
    /// Segment and whole-body mass properties.
    MassProperties,
    /// Muscle path points, wrap tangent points and lengths.
    MusclePaths,
    /// Moment arms of every muscle about every unlocked coordinate.
    MomentArms,
    /// External loads and their generalised forces.
    Loads,
    /// Activations from static optimisation (and the maximal load of a study combination).
    StaticOptimisation,
    /// Forward dynamics of the solved state (e.g. the rapier replay).
    ForwardDynamics,
    /// Streaming and recording.
    Record,
}

/// The label of the schedule one tick runs.
#[derive(ScheduleLabel, Debug, Clone, PartialEq, Eq, Hash)]
pub struct MechanicsTick;

/// A piece of the pipeline: a stage (kinematics, paths, loads…) or an integration (Rerun
/// recording, rapier dynamics, your own loads). Bevy's pattern: `build` adds resources and
/// systems in the stage's [`MechanicsSystems`] set.
pub trait Plugin {
    /// Adds resources and systems to the simulation.
    fn build(&self, sim: &mut Sim);
}

/// Why a model could not be spawned.
#[derive(Debug, thiserror::Error)]
pub enum SimError {
    /// [`validate`](fn@crate::model::validate) found issues (all listed) in the model to spawn.
    #[error("the model is invalid:\n{}", .0.iter().map(|i| format!("  - {i}")).collect::<Vec<_>>().join("\n"))]
    InvalidModel(Vec<ModelIssue>),
}

/// A world, its tick schedule, and the entities of one model.
pub struct Sim {
    /// The ECS world: the model's entities and the stage resources.
    pub world: World,
    /// The systems one tick runs, in the mechanics sets' order.
    pub schedule: Schedule,
}

impl Default for Sim {
    fn default() -> Self {
        Sim::new()
    }
}

impl Sim {
    /// A simulation with the mechanics sets configured in order and every stage plugin
    /// ([`MechanicsPlugins`]): kinematics, mass properties, muscle paths and moment arms, loads,
    /// static optimisation. Add integrations (recording, forward dynamics) with
    /// [`Sim::add_plugin`].
    pub fn new() -> Sim {
        let mut sim = Sim::empty();
        sim.add_plugin(MechanicsPlugins);
        sim
    }

    /// A simulation with the mechanics sets configured in order and no systems: build your own
    /// pipeline from the stage plugins.
    pub fn empty() -> Sim {
        let mut schedule = Schedule::new(MechanicsTick);
        schedule.configure_sets(
            (
                MechanicsSystems::Kinematics,
                MechanicsSystems::MassProperties,
                MechanicsSystems::MusclePaths,
                MechanicsSystems::MomentArms,
                MechanicsSystems::Loads,
                MechanicsSystems::StaticOptimisation,
                MechanicsSystems::ForwardDynamics,
                MechanicsSystems::Record,
            )
                .chain(),
        );
        let mut world = World::new();
        world.init_resource::<MomentArmSettings>();
        world.init_resource::<KinematicState>();
        world.init_resource::<Tick>();
        Sim { world, schedule }
    }

    /// A simulation with `model` spawned (validated first).
    pub fn from_model(model: Model) -> Result<Sim, SimError> {
        let mut sim = Sim::new();
        sim.spawn_model(model)?;
        Ok(sim)
    }

    /// Adds a plugin.
    pub fn add_plugin(&mut self, plugin: impl Plugin) -> &mut Sim {
        plugin.build(self);
        self
    }

    /// Validates `model` and spawns ground, bodies, coordinates and joints as entities.
    pub fn spawn_model(&mut self, model: Model) -> Result<(), SimError> {
        let issues = model::validate(&model);
        if !issues.is_empty() {
            return Err(SimError::InvalidModel(issues));
        }
        let tree = model::validate::build_tree(&model).map_err(|e| {
            SimError::InvalidModel(vec![ModelIssue {
                message: e.to_string(),
                at: None,
            }])
        })?;
        let world = &mut self.world;
        let ground = world
            .spawn((
                Ground,
                BodyIndex(0),
                GlobalPose(glam::DAffine3::IDENTITY),
                Name::new(model::GROUND),
            ))
            .id();
        let mut bodies = vec![ground];
        for (i, b) in model.bodies.iter().enumerate() {
            bodies.push(
                world
                    .spawn((
                        Body(b.clone()),
                        BodyIndex(i + 1),
                        GlobalPose(glam::DAffine3::IDENTITY),
                        Name::new(b.name.clone()),
                    ))
                    .id(),
            );
        }
        let coordinates: Vec<Entity> = model
            .coordinates
            .iter()
            .enumerate()
            .map(|(i, c)| {
                world
                    .spawn((
                        Coordinate(c.clone()),
                        CoordinateIndex(i),
                        CoordinateValue(c.default),
                        CoordinateSpeed(0.0),
                        Name::new(c.name.clone()),
                    ))
                    .id()
            })
            .collect();
        for j in &model.joints {
            let index = |name: &str| model.body_index(name).map(|i| bodies[i]);
            let (Some(parent), Some(child)) = (index(&j.parent), index(&j.child)) else {
                continue; // unreachable after validation
            };
            let owned = j
                .coordinates
                .iter()
                .filter_map(|n| model.coordinate_index(n).map(|i| coordinates[i]))
                .collect();
            world.spawn((
                Joint {
                    model: j.clone(),
                    parent,
                    child,
                    coordinates: owned,
                },
                Name::new(j.name.clone()),
            ));
        }
        for w in &model.wrap_surfaces {
            world.spawn((WrapSurfaceSpec(w.clone()), Name::new(w.name.clone())));
        }
        if !model.muscles.is_empty() {
            let path_model = crate::paths::path::PathModel::new(&model).map_err(|e| {
                SimError::InvalidModel(vec![ModelIssue {
                    message: e.to_string(),
                    at: None,
                }])
            })?;
            let history = crate::paths::path::WrapHistory::new(&path_model);
            let muscles = model
                .muscles
                .iter()
                .enumerate()
                .map(|(i, m)| {
                    world
                        .spawn((
                            MuscleSpec(m.clone()),
                            MuscleIndex(i),
                            MusclePathGeometry::default(),
                            MomentArms::default(),
                            Activation::default(),
                            Name::new(m.name.clone()),
                        ))
                        .id()
                })
                .collect();
            world.insert_resource(CompiledPaths {
                model: path_model,
                muscles,
            });
            world.insert_resource(PathHistory(history));
        }
        world.insert_resource(Kinematics {
            tree,
            bodies,
            coordinates,
        });
        world.insert_resource(ModelResource(model));
        Ok(())
    }

    /// Sets a coordinate's value by name (rad or m). Returns false when no such coordinate exists.
    pub fn set_coordinate(&mut self, name: &str, value: f64) -> bool {
        let Some(model) = self.world.get_resource::<ModelResource>() else {
            return false;
        };
        let Some(i) = model.0.coordinate_index(name) else {
            return false;
        };
        let entity = self.world.resource::<Kinematics>().coordinates[i];
        if let Some(mut v) = self.world.get_mut::<CoordinateValue>(entity) {
            v.0 = value;
        }
        true
    }

    /// Runs one tick of every stage.
    pub fn tick(&mut self) {
        self.schedule.run(&mut self.world);
        self.world.resource_mut::<Tick>().0 += 1;
    }

    /// The current global pose of a body by name.
    pub fn body_pose(&self, name: &str) -> Option<glam::DAffine3> {
        let model = self.world.get_resource::<ModelResource>()?;
        let i = model.0.body_index(name)?;
        self.world
            .resource::<KinematicState>()
            .poses
            .get(i)
            .copied()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::joint::JointType;
    use crate::model::{
        Body, Coordinate as ModelCoordinate, CoordinateKind, Joint as ModelJoint, Offset,
    };
    use glam::{DMat3, DVec3};

    fn link(name: &str) -> Body {
        Body {
            name: name.into(),
            mass: 1.0,
            com: DVec3::new(0.0, -0.2, 0.0),
            inertia: DMat3::IDENTITY * 0.01,
            meshes: vec![],
            declared_at: None,
        }
    }

    fn pin(name: &str, parent: &str, child: &str, y: f64, coordinate: &str) -> ModelJoint {
        ModelJoint {
            name: name.into(),
            joint_type: JointType::Pin,
            parent: parent.into(),
            child: child.into(),
            parent_offset: Offset {
                translation: DVec3::new(0.0, y, 0.0),
                orientation_xyz: DVec3::ZERO,
            },
            child_offset: Offset::default(),
            coordinates: vec![coordinate.into()],
            transform: JointType::Pin.transform(&[0]).unwrap(),
            declared_at: None,
        }
    }

    fn coordinate(name: &str, default: f64) -> ModelCoordinate {
        ModelCoordinate {
            name: name.into(),
            kind: CoordinateKind::Rotational,
            default,
            range: [-3.0, 3.0],
            locked: false,
            clamped: true,
            declared_at: None,
        }
    }

    /// Bevy-style test: a bare world, one tick, assertions on components.
    #[test]
    fn one_tick_places_a_two_link_pendulum() {
        let model = Model {
            name: "pendulum".into(),
            bodies: vec![link("upper"), link("lower")],
            joints: vec![
                pin("shoulder", "ground", "upper", 0.0, "q1"),
                pin("elbow", "upper", "lower", -0.4, "q2"),
            ],
            coordinates: vec![coordinate("q1", 0.5), coordinate("q2", 0.0)],
            ..Default::default()
        };
        let mut sim = Sim::from_model(model).unwrap();
        assert!(sim.set_coordinate("q2", 0.25));
        sim.tick();
        let lower = sim.body_pose("lower").unwrap();
        let expected = DVec3::new(0.4 * 0.5f64.sin(), -0.4 * 0.5f64.cos(), 0.0);
        assert!((lower.translation - expected).length() < 1e-12);
        let mut q = sim.world.query::<(&Name, &GlobalPose)>();
        let found = q
            .iter(&sim.world)
            .find(|(n, _)| n.as_str() == "lower")
            .unwrap();
        assert!((found.1.0.translation - expected).length() < 1e-12);
        assert_eq!(sim.world.resource::<Tick>().0, 1);
        // Clamping: a value past the range is held at the bound.
        sim.set_coordinate("q1", 10.0);
        sim.tick();
        assert!((sim.world.resource::<KinematicState>().q[0] - 3.0).abs() < 1e-15);
    }

    #[test]
    fn invalid_model_is_refused() {
        let model = Model {
            name: "bad".into(),
            bodies: vec![link("upper")],
            joints: vec![pin("shoulder", "grund", "upper", 0.0, "q1")],
            coordinates: vec![coordinate("q1", 0.0)],
            ..Default::default()
        };
        let err = Sim::from_model(model).err().unwrap();
        assert!(
            err.to_string().contains("unknown parent body 'grund'"),
            "{err}"
        );
    }
}
