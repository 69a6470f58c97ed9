//! Joint kinematics: coordinate functions, spatial transforms, named joint types, rotation
//! conventions and forward kinematics over the body tree.

pub(crate) mod forward;
pub(crate) mod functions;
pub(crate) mod joint;
pub(crate) mod rotation;
pub(crate) mod spatial_transform;

pub use forward::*;
pub use functions::*;
pub use joint::*;
pub use rotation::*;
pub use spatial_transform::*;
