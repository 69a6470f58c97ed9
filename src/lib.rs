//! Paleomech: musculoskeletal models of extinct animals, from bone meshes to the maximal ground
//! reaction force a limb can withstand (Bishop, Cuff & Hutchinson 2021).
//!
//! This crate is the command-line tool and a thin facade over [`paleomech_engine`].

pub mod cli;
pub mod scene_io;

pub use scene_io::FileIo;

pub use paleomech_engine as engine;
