//! Edits that turn a model element MuJoCo cannot carry into one it can, applied to an engine
//! [`Model`] so that the engine can measure what each edit changes (docs/mujoco.md
//! §Approximations). Pure functions of the model.

use glam::DVec3;
use paleomech_engine::model::{Model, Offset, PathPointKind, WrapShape, WrapSide};

/// One edit of a model.
#[derive(Debug, Clone, PartialEq)]
pub enum Substitution {
    /// Surface `surface` gets a new shape, frame and side.
    Shape {
        /// The wrap surface's name.
        surface: String,
        /// The new shape (sphere or cylinder).
        shape: WrapShape,
        /// The new wrap frame on the same body.
        offset: Offset,
        /// The side constraint in the new frame.
        side: WrapSide,
    },
    /// Point `point` of muscle `muscle` becomes a fixed point at `location` (body frame, m).
    FixPoint {
        /// Muscle index.
        muscle: usize,
        /// Point index in the muscle's list.
        point: usize,
        /// Location in the point's body frame, m.
        location: DVec3,
    },
    /// Point `point` of muscle `muscle` is removed (wrap ranges are renumbered).
    DropPoint {
        /// Muscle index.
        muscle: usize,
        /// Point index in the muscle's list.
        point: usize,
    },
    /// Wrap `wrap` of muscle `muscle` applies to the one segment from defined point `segment`
    /// to `segment + 1` (0-based).
    WrapSegment {
        /// Muscle index.
        muscle: usize,
        /// Index in the muscle's wraps.
        wrap: usize,
        /// First point of the segment, 0-based.
        segment: usize,
    },
    /// Wrap `wrap` of muscle `muscle` is removed.
    DropWrap {
        /// Muscle index.
        muscle: usize,
        /// Index in the muscle's wraps.
        wrap: usize,
    },
}

/// Applies `subs` to `model`: shapes, fixed points and segments first, then removals from the
/// last index to the first so that the indices of one batch all refer to the model as given.
pub fn apply_all(model: &mut Model, subs: &[Substitution]) {
    for s in subs {
        match s {
            Substitution::Shape {
                surface,
                shape,
                offset,
                side,
            } => {
                if let Some(w) = model.wrap_surfaces.iter_mut().find(|w| &w.name == surface) {
                    w.shape = *shape;
                    w.offset = *offset;
                    w.side = *side;
                }
            }
            Substitution::FixPoint {
                muscle,
                point,
                location,
            } => {
                let p = &mut model.muscles[*muscle].points[*point];
                p.location = *location;
                p.kind = PathPointKind::Fixed;
            }
            Substitution::WrapSegment {
                muscle,
                wrap,
                segment,
            } => {
                let s = *segment as i32;
                model.muscles[*muscle].wraps[*wrap].range = Some([s + 1, s + 2]);
            }
            Substitution::DropPoint { .. } | Substitution::DropWrap { .. } => {}
        }
    }
    let mut drops: Vec<&Substitution> = subs
        .iter()
        .filter(|s| {
            matches!(
                s,
                Substitution::DropPoint { .. } | Substitution::DropWrap { .. }
            )
        })
        .collect();
    drops.sort_by_key(|s| match s {
        Substitution::DropPoint { muscle, point } => std::cmp::Reverse((*muscle, 0, *point)),
        Substitution::DropWrap { muscle, wrap } => std::cmp::Reverse((*muscle, 1, *wrap)),
        _ => std::cmp::Reverse((0, 0, 0)),
    });
    for s in drops {
        match s {
            Substitution::DropPoint { muscle, point } => drop_point(model, *muscle, *point),
            Substitution::DropWrap { muscle, wrap } => {
                model.muscles[*muscle].wraps.remove(*wrap);
            }
            _ => {}
        }
    }
}

/// The 0-based span (first, last) of defined points a wrap range covers among `n` points, as
/// the engine reads OpenSim's 1-based range (−1 or 0 = the ends).
pub fn span(range: Option<[i32; 2]>, n: usize) -> (usize, usize) {
    let last = n.saturating_sub(1);
    match range {
        None => (0, last),
        Some([a, b]) => {
            let s = if a < 1 { 0 } else { (a as usize - 1).min(last) };
            let e = if b < 1 {
                last
            } else {
                (b as usize - 1).min(last)
            };
            (s.min(e), s.max(e))
        }
    }
}

/// Removes point `d` of muscle `m` and renumbers its wraps' ranges so that they still cover
/// the same remaining points.
fn drop_point(model: &mut Model, m: usize, d: usize) {
    let muscle = &mut model.muscles[m];
    let n = muscle.points.len();
    for w in &mut muscle.wraps {
        let (mut s, mut e) = span(w.range, n);
        if s > d {
            s -= 1;
        }
        if e >= d && e > 0 {
            e -= 1;
        }
        w.range = Some([s.min(e) as i32 + 1, e.max(s) as i32 + 1]);
    }
    muscle.points.remove(d);
}

#[cfg(test)]
mod tests {
    use super::span;

    #[test]
    fn spans_follow_the_engine_reading_of_ranges() {
        assert_eq!(span(None, 4), (0, 3));
        assert_eq!(span(Some([-1, -1]), 4), (0, 3));
        assert_eq!(span(Some([2, 3]), 4), (1, 2));
        assert_eq!(span(Some([3, 9]), 4), (2, 3));
    }
}
