//! The ECS shell around the numerics: components, the public system sets, the `Sim` builder and
//! the `Plugin` trait (Bevy's pattern), the stage plugins and the thin systems of each stage.

pub(crate) mod components;
pub(crate) mod kinematics_system;
pub(crate) mod loads_system;
pub(crate) mod mass_system;
pub(crate) mod muscle_system;
pub(crate) mod plugins;
pub(crate) mod sim;
pub(crate) mod study_system;

pub use components::*;
pub use kinematics_system::*;
pub use loads_system::*;
pub use mass_system::*;
pub use muscle_system::*;
pub use study_system::*;

pub use loads_system::{GeneralisedLoads, LoadCase, LoadFactor, StaticOptimisationResult};
pub use plugins::{
    KinematicsPlugin, LoadsPlugin, MassPlugin, MechanicsPlugins, PathsPlugin,
    StaticOptimisationPlugin,
};
pub use sim::{MechanicsSystems, MechanicsTick, Plugin, Sim, SimError};
pub use study_system::{StudyCursor, StudyOutcome, StudyRun, run_study_in};
