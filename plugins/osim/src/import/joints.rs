//! Joints: the named OpenSim joint types and CustomJoint spatial transforms, with their
//! coordinates; TransformAxis functions of zero or one coordinate.

use super::frames::compose;
use super::functions::{constant_value, find_function, is_function_tag, parse_function};
use super::*;
use paleomech_engine::kinematics::body_fixed_xyz_angles;

/// Motion-related joint tags.
const JOINT_HANDLED: &[&str] = &[
    "socket_parent_frame",
    "socket_child_frame",
    "coordinates",
    "frames",
    "SpatialTransform",
];

impl Importer<'_> {
    pub(super) fn parse_joint(
        &self,
        ctx: &mut Ctx,
        j: Node,
    ) -> Result<(Joint, Vec<Coordinate>), OsimError> {
        let jt = tag(j);
        let jname = j.attribute("name").unwrap_or_default().to_string();
        let owner = format!("/jointset/{jname}");
        let jtype = match jt {
            "CustomJoint" => JointType::Custom,
            "PinJoint" => JointType::Pin,
            "UniversalJoint" => JointType::Universal,
            "BallJoint" => JointType::Ball,
            "WeldJoint" => JointType::Weld,
            "SliderJoint" => JointType::Slider,
            "FreeJoint" => JointType::Free,
            "GimbalJoint" | "PlanarJoint" => JointType::Custom,
            other => {
                return Err(ctx.err(
                    j,
                    format!(
                        "unsupported joint type <{other}>: use CustomJoint, PinJoint, UniversalJoint, BallJoint, WeldJoint, SliderJoint, FreeJoint, GimbalJoint or PlanarJoint"
                    ),
                ));
            }
        };
        ctx.audit(j, JOINT_HANDLED, &[]);
        let parent_socket = child(j, "socket_parent_frame")
            .ok_or_else(|| ctx.err(j, "joint without <socket_parent_frame>"))?;
        let child_socket = child(j, "socket_child_frame")
            .ok_or_else(|| ctx.err(j, "joint without <socket_child_frame>"))?;
        let parent = self.socket_frame(ctx, parent_socket, &owner, &text(parent_socket))?;
        let childf = self.socket_frame(ctx, child_socket, &owner, &text(child_socket))?;
        if childf.body == GROUND {
            return Err(ctx.err(
                child_socket,
                "the child frame of a joint cannot be on ground",
            ));
        }
        // Coordinates.
        let mut coord_nodes = Vec::new();
        if let Some(cs) = child(j, "coordinates") {
            for c in elements(cs) {
                if tag(c) != "Coordinate" {
                    ctx.warn(
                        WarningKind::Unsupported,
                        c,
                        format!(
                            "<{}> in a joint's coordinates is not a Coordinate; ignored",
                            tag(c)
                        ),
                    );
                    continue;
                }
                coord_nodes.push(c);
            }
        }
        let names: Vec<String> = coord_nodes
            .iter()
            .map(|c| {
                c.attribute("name")
                    .map(str::to_string)
                    .ok_or_else(|| ctx.err(*c, "Coordinate without a name attribute"))
            })
            .collect::<Result<_, _>>()?;
        let n = names.len();
        let local: Vec<usize> = (0..n).collect();
        let (transform, rotational): (SpatialTransform, Vec<bool>) = match jt {
            "CustomJoint" => {
                let st = child(j, "SpatialTransform")
                    .ok_or_else(|| ctx.err(j, "CustomJoint without <SpatialTransform>"))?;
                let t = self.parse_spatial_transform(ctx, st, &names)?;
                let rot = (0..n)
                    .map(|k| {
                        let in_rot = t
                            .rotations
                            .iter()
                            .any(|a| a.terms.iter().any(|x| x.coordinate == k && !is_const(x)));
                        let in_tr = t
                            .translations
                            .iter()
                            .any(|a| a.terms.iter().any(|x| x.coordinate == k && !is_const(x)));
                        in_rot || !in_tr
                    })
                    .collect();
                (t, rot)
            }
            "GimbalJoint" | "PlanarJoint" => {
                let want = 3;
                if n != want {
                    return Err(ctx.err(j, format!("{jt} needs {want} coordinates, found {n}")));
                }
                let d = TransformAxis::driven;
                let f = TransformAxis::fixed;
                if jt == "GimbalJoint" {
                    (
                        SpatialTransform {
                            rotations: [d(DVec3::X, 0), d(DVec3::Y, 1), d(DVec3::Z, 2)],
                            translations: [f(DVec3::X), f(DVec3::Y), f(DVec3::Z)],
                        },
                        vec![true; 3],
                    )
                } else {
                    (
                        SpatialTransform {
                            rotations: [d(DVec3::Z, 0), f(DVec3::X), f(DVec3::Y)],
                            translations: [d(DVec3::X, 1), d(DVec3::Y, 2), f(DVec3::Z)],
                        },
                        vec![true, false, false],
                    )
                }
            }
            _ => {
                let t = jtype.transform(&local).ok_or_else(|| {
                    ctx.err(
                        j,
                        format!(
                            "{jt} needs {} coordinate(s), found {n}",
                            jtype.coordinate_count().unwrap_or(0)
                        ),
                    )
                })?;
                (t, jtype.rotational_flags())
            }
        };
        let mut coords = Vec::with_capacity(n);
        for (k, c) in coord_nodes.iter().enumerate() {
            ctx.audit(
                *c,
                &["default_value", "range", "locked", "clamped"],
                &["motion_type", "default_speed_value"],
            );
            let range = match child(*c, "range") {
                Some(r) => {
                    let v = ctx.fixed_numbers(r, 2)?;
                    if v[0] > v[1] {
                        return Err(ctx.err(
                            r,
                            format!("range minimum {} is above its maximum {}", v[0], v[1]),
                        ));
                    }
                    [v[0], v[1]]
                }
                None => [-10.0, 10.0],
            };
            coords.push(Coordinate {
                name: names[k].clone(),
                kind: if rotational[k] {
                    CoordinateKind::Rotational
                } else {
                    CoordinateKind::Translational
                },
                default: ctx.scalar(*c, "default_value", Some(0.0))?,
                range,
                locked: ctx.boolean(*c, "locked", false)?,
                clamped: ctx.boolean(*c, "clamped", false)?,
                declared_at: Some(pos(ctx, *c)),
            });
        }
        // A joint without coordinates whose transform holds constants (a scaled WeldJoint-like
        // CustomJoint): the constant pose X_FM moves into the parent offset, exactly.
        let (parent_offset, transform) = if names.is_empty() && !transform.coordinates().is_empty()
        {
            let x = transform.pose(&[0.0]);
            let fm = Offset {
                translation: x.translation,
                orientation_xyz: body_fixed_xyz_angles(x.matrix3),
            };
            (compose(&parent.offset, &fm), SpatialTransform::weld())
        } else {
            (parent.offset, transform)
        };
        Ok((
            Joint {
                name: jname,
                joint_type: jtype,
                parent: parent.body,
                child: childf.body,
                parent_offset,
                child_offset: childf.offset,
                coordinates: names,
                transform,
                declared_at: Some(pos(ctx, j)),
            },
            coords,
        ))
    }

    fn parse_spatial_transform(
        &self,
        ctx: &mut Ctx,
        st: Node,
        names: &[String],
    ) -> Result<SpatialTransform, OsimError> {
        const AXES: [&str; 6] = [
            "rotation1",
            "rotation2",
            "rotation3",
            "translation1",
            "translation2",
            "translation3",
        ];
        let defaults = [DVec3::X, DVec3::Y, DVec3::Z, DVec3::X, DVec3::Y, DVec3::Z];
        let mut axes: Vec<TransformAxis> =
            defaults.iter().map(|a| TransformAxis::fixed(*a)).collect();
        for ta in elements(st) {
            if tag(ta) != "TransformAxis" {
                ctx.warn(
                    WarningKind::Unsupported,
                    ta,
                    format!(
                        "unsupported element <{}> in SpatialTransform was ignored",
                        tag(ta)
                    ),
                );
                continue;
            }
            let aname = ta.attribute("name").unwrap_or_default();
            let Some(i) = AXES.iter().position(|x| *x == aname) else {
                return Err(ctx.err(
                    ta,
                    format!("TransformAxis name '{aname}' is not rotation1..3 or translation1..3"),
                ));
            };
            let axis = ctx.vec3(ta, "axis", Some(defaults[i]))?;
            let len = axis.length();
            if len < 1e-12 {
                return Err(ctx.err(ta, "TransformAxis <axis> is the zero vector"));
            }
            // OpenSim normalises the axis; an axis already unit to rounding is kept bit for bit
            // so that export → import reproduces it exactly.
            let axis = if (len - 1.0).abs() <= 4.0 * f64::EPSILON {
                axis
            } else {
                axis / len
            };
            let coord_names: Vec<String> = child(ta, "coordinates")
                .map(|c| text(c).split_whitespace().map(str::to_string).collect())
                .unwrap_or_default();
            let fnode = child(ta, "function")
                .and_then(find_function)
                .or_else(|| find_function(ta));
            let audit_handled: &[&str] = &["coordinates", "axis", "function"];
            for c in elements(ta) {
                let t = tag(c);
                if !audit_handled.contains(&t)
                    && !is_function_tag(t)
                    && !crate::xml::SILENT.contains(&t)
                {
                    ctx.warn(
                        WarningKind::Unsupported,
                        c,
                        format!("unsupported element <{t}> was ignored"),
                    );
                }
            }
            let function = match fnode {
                Some(f) => Some(parse_function(ctx, f)?),
                None => None,
            };
            let terms = match coord_names.len() {
                0 => match function {
                    None => Vec::new(),
                    Some(f) => match constant_value(&f) {
                        Some(0.0) => Vec::new(),
                        // The term's coordinate index is never read by a constant; a joint
                        // without coordinates folds it into its parent offset (parse_joint).
                        Some(v) => vec![AxisTerm {
                            coordinate: 0,
                            function: CoordinateFunction::Constant(v),
                        }],
                        None => {
                            return Err(ctx.err(
                                ta,
                                format!(
                                    "TransformAxis '{aname}' has no coordinates but a function that reads its argument ({}): OpenSim 4.6 evaluates it with an empty argument (it crashes or returns an arbitrary value), so the axis has no defined value; name its coordinate in <coordinates> or use a Constant",
                                    fnode.map(tag).unwrap_or_default()
                                ),
                            ));
                        }
                    },
                },
                1 => {
                    let k = names
                        .iter()
                        .position(|x| *x == coord_names[0])
                        .ok_or_else(|| {
                            ctx.err(
                                ta,
                                format!(
                                    "unknown coordinate '{}': the joint's coordinates are {:?}",
                                    coord_names[0], names
                                ),
                            )
                        })?;
                    vec![AxisTerm {
                        coordinate: k,
                        function: function.unwrap_or_else(CoordinateFunction::identity),
                    }]
                }
                m => {
                    return Err(ctx.err(
                        ta,
                        format!("TransformAxis driven by {m} coordinates (a multi-variable function) is not supported"),
                    ));
                }
            };
            axes[i] = TransformAxis { axis, terms };
        }
        let mut it = axes.into_iter();
        let mut next = || it.next().unwrap_or_else(|| TransformAxis::fixed(DVec3::X));
        Ok(SpatialTransform {
            rotations: [next(), next(), next()],
            translations: [next(), next(), next()],
        })
    }
}
