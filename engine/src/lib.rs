//! Paleomech engine: an ECS (bevy_ecs) around pure numerics for musculoskeletal models of extinct
//! animals, after Bishop, Cuff & Hutchinson (2021) "How to build a dinosaur".
//!
//! Stages follow the paper's workflow; each folder holds the pure functions of one stage.

pub mod build;
pub mod ecs;
pub mod finite;
pub mod geometry;
pub mod kinematics;
pub mod loads;
pub mod mass;
pub mod model;
pub mod optimize;
pub mod paths;
pub mod physiology;
pub mod prelude;
pub mod rom;
pub mod scene;
pub mod sweep;
pub mod text_position;
