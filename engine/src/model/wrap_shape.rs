//! The wrap surfaces' shapes as the user specified them: sphere, cylinder, ellipsoid and torus
//! (dimensions in metres, in the wrap frame), the side constraint, the wrapping mode and the
//! ellipsoid plane method. The algorithms that wrap a path over them are in
//! [`crate::paths::wrap`].

use serde::{Deserialize, Serialize};

use glam::DVec3;

/// A coordinate axis of a wrap surface's frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Axis {
    /// The wrap frame's x axis (index 0).
    X,
    /// The wrap frame's y axis (index 1).
    Y,
    /// The wrap frame's z axis (index 2).
    Z,
}

impl Axis {
    /// Index of the axis (0, 1, 2).
    pub fn index(self) -> usize {
        match self {
            Axis::X => 0,
            Axis::Y => 1,
            Axis::Z => 2,
        }
    }
}

/// OpenSim's `quadrant`: which half-space of the wrap frame the path must pass through.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum WrapSide {
    /// Unconstrained (`all`): the shortest wrap is taken.
    All,
    /// The path must pass on the side where `axis` coordinate has the sign `sign` (+1 or -1).
    Constrained {
        /// The wrap-frame axis whose coordinate is constrained.
        axis: Axis,
        /// Required sign of that coordinate: +1 or −1.
        sign: i8,
    },
}

impl WrapSide {
    /// Parses OpenSim's quadrant strings: `all`, `+x`, `-x`, `x` (= `+x`), `+y`, … Returns
    /// `None` for anything else; callers turn that into an error naming the file and line.
    pub fn parse(s: &str) -> Option<WrapSide> {
        let t = s.trim().to_ascii_lowercase();
        if t == "all" || t.is_empty() {
            return Some(WrapSide::All);
        }
        let (sign, rest) = match t.as_bytes()[0] {
            b'+' => (1, &t[1..]),
            b'-' => (-1, &t[1..]),
            _ => (1, &t[..]),
        };
        let axis = match rest {
            "x" => Axis::X,
            "y" => Axis::Y,
            "z" => Axis::Z,
            _ => return None,
        };
        Some(WrapSide::Constrained { axis, sign })
    }
}

/// Which algorithm family computes wrapped paths.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum WrapMode {
    /// Reproduce OpenSim 4.6's wrapping algorithms (imported models agree with OpenSim).
    OpenSim,
    /// Exact shortest paths (geodesics), continuous in the coordinates (default for scenes).
    #[default]
    Geodesic,
    /// MuJoCo 4.1's tendon wrapping: the geodesic over spheres and infinite cylinders, with
    /// MuJoCo's side-site rule for a constrained side (a side site far out along the side axis;
    /// `paleomech export-mjcf` writes it so). Ellipsoids and tori keep their geodesic.
    MuJoCo,
}

/// OpenSim's ellipsoid wrapping-plane method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum EllipsoidMethod {
    /// OpenSim's default `hybrid`: the axial (Frans) plane point, blended into the fan average
    /// of closest points along the entry–exit chord when the path is oblique to every axis.
    #[default]
    Hybrid,
    /// `midpoint`: the closest ellipsoid point to the midpoint of the entry–exit chord.
    Midpoint,
    /// `axial`: the Frans point, the closest point in the section by the zero plane of the axis
    /// the path runs most nearly along.
    Axial,
}

/// The geometric shape of a wrap surface.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum WrapShape {
    /// A sphere ([`WrapSphere`]).
    Sphere(WrapSphere),
    /// A finite cylinder ([`WrapCylinder`]).
    Cylinder(WrapCylinder),
    /// A triaxial ellipsoid ([`WrapEllipsoid`]).
    Ellipsoid(WrapEllipsoid),
    /// A torus ([`WrapTorus`]).
    Torus(WrapTorus),
}

/// Sphere of radius `radius` centred at the wrap frame origin.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WrapSphere {
    /// Radius, m.
    pub radius: f64,
}

/// Cylinder of radius `radius` about the wrap frame's z axis, extent z ∈ [−length/2, length/2].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WrapCylinder {
    /// Radius, m.
    pub radius: f64,
    /// Length along z, m.
    pub length: f64,
}

/// Ellipsoid with semi-axes `radii` along the wrap frame's x, y, z axes, centred at the origin.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WrapEllipsoid {
    /// Semi-axis lengths along x, y, z, m.
    pub radii: DVec3,
}

/// Torus: ring of radius `outer_radius` in the wrap frame's z = 0 plane, tube radius
/// `inner_radius` (OpenSim's naming).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WrapTorus {
    /// Tube radius, m.
    pub inner_radius: f64,
    /// Ring radius (centre of the tube to the torus axis), m.
    pub outer_radius: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_opensim_quadrants() {
        assert_eq!(WrapSide::parse("all"), Some(WrapSide::All));
        assert_eq!(
            WrapSide::parse("-y"),
            Some(WrapSide::Constrained {
                axis: Axis::Y,
                sign: -1
            })
        );
        assert_eq!(
            WrapSide::parse("x"),
            Some(WrapSide::Constrained {
                axis: Axis::X,
                sign: 1
            })
        );
        assert_eq!(WrapSide::parse("+w"), None);
    }
}
