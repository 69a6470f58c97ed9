//! Frames: component paths, offset frames owned by ground, bodies and joints (chained), and
//! their resolution to a body and a pose in it.

use super::*;
use paleomech_engine::kinematics::body_fixed_xyz_angles;

/// Collapses `.` and `..` in an absolute component path.
pub(super) fn normalise(path: &str) -> String {
    let mut parts: Vec<&str> = Vec::new();
    for p in path.split('/') {
        match p {
            "" | "." => {}
            ".." => {
                parts.pop();
            }
            other => parts.push(other),
        }
    }
    format!("/{}", parts.join("/"))
}

/// The socket path `rel` as seen from the component at `owner`.
pub(super) fn join_path(owner: &str, rel: &str) -> String {
    if rel.starts_with('/') {
        normalise(rel)
    } else {
        normalise(&format!("{owner}/{rel}"))
    }
}

/// The offset that composes `outer` (frame in body) with `inner` (sub-frame in frame).
pub(super) fn compose(outer: &Offset, inner: &Offset) -> Offset {
    if *outer == Offset::default() {
        return *inner;
    }
    if *inner == Offset::default() {
        return *outer;
    }
    let a = outer.to_affine() * inner.to_affine();
    Offset {
        translation: a.translation,
        orientation_xyz: body_fixed_xyz_angles(a.matrix3),
    }
}

impl Importer<'_> {
    pub(super) fn frames_clear_roots(&mut self) {
        self.frames.clear();
    }

    /// Registers a `PhysicalOffsetFrame` element owned by the component at `owner`.
    pub(super) fn add_frame(
        &mut self,
        ctx: &mut Ctx,
        f: Node,
        owner: &str,
    ) -> Result<(), OsimError> {
        if tag(f) != "PhysicalOffsetFrame" {
            ctx.warn(
                WarningKind::Unsupported,
                f,
                format!("<{}> is not a PhysicalOffsetFrame; ignored", tag(f)),
            );
            return Ok(());
        }
        let name = f
            .attribute("name")
            .ok_or_else(|| ctx.err(f, "PhysicalOffsetFrame without a name attribute"))?;
        ctx.audit(
            f,
            &[
                "socket_parent",
                "translation",
                "orientation",
                "attached_geometry",
                "WrapObjectSet",
                "components",
            ],
            &[],
        );
        let parent = ctx.string(f, "socket_parent");
        if parent.is_empty() {
            return Err(ctx.err(
                f,
                "PhysicalOffsetFrame without <socket_parent>: name the frame it is fixed on (e.g. /bodyset/femur)",
            ));
        }
        let offset = Offset {
            translation: ctx.vec3(f, "translation", Some(DVec3::ZERO))?,
            orientation_xyz: ctx.vec3(f, "orientation", Some(DVec3::ZERO))?,
        };
        let path = join_path(owner, name);
        self.frames.insert(
            path.clone(),
            RawFrame {
                path,
                parent,
                offset,
                line: ctx.line(f),
                element: crate::xml::elem_path(f),
            },
        );
        Ok(())
    }

    /// Registers the offset frames in `<components>` of a ground/body element, and their wraps
    /// and meshes.
    pub(super) fn collect_owned_frames<'a, 'i>(
        &mut self,
        ctx: &mut Ctx,
        n: Node<'a, 'i>,
        owner: &str,
        wraps: &mut Vec<(Node<'a, 'i>, String)>,
        meshes: &mut Vec<(Node<'a, 'i>, String)>,
    ) -> Result<(), OsimError> {
        if let Some(comps) = child(n, "components") {
            for f in elements(comps) {
                if tag(f) == "PhysicalOffsetFrame" {
                    self.add_frame(ctx, f, owner)?;
                    let name = f.attribute("name").unwrap_or_default();
                    let fpath = join_path(owner, name);
                    collect_wraps_and_meshes(f, &fpath, wraps, meshes);
                    self.collect_owned_frames(ctx, f, &fpath, wraps, meshes)?;
                } else {
                    ctx.warn(
                        WarningKind::Unsupported,
                        f,
                        format!("component <{}> is not imported", tag(f)),
                    );
                }
            }
        }
        Ok(())
    }

    /// Resolves the frame at absolute `path` to a body and the frame's pose in that body.
    pub(super) fn resolve(&self, path: &str, depth: usize) -> Option<ResolvedFrame> {
        if path == "/ground" {
            return Some(ResolvedFrame {
                body: GROUND.to_string(),
                offset: Offset::default(),
            });
        }
        if let Some(b) = path.strip_prefix("/bodyset/")
            && self.bodies.iter().any(|x| x == b)
        {
            return Some(ResolvedFrame {
                body: b.to_string(),
                offset: Offset::default(),
            });
        }
        if depth > 32 {
            return None;
        }
        let raw = self.frames.get(path)?;
        let parent_path = join_path(&raw.path, &raw.parent);
        // OpenSim resolves a frame's socket relative to the frame's owner as well.
        let parent = self
            .resolve(&parent_path, depth + 1)
            .or_else(|| {
                let owner = raw.path.rsplit_once('/').map(|(o, _)| o).unwrap_or("");
                self.resolve(&join_path(owner, &raw.parent), depth + 1)
            })
            .or_else(|| self.resolve_loose(&raw.parent, depth + 1))?;
        Some(ResolvedFrame {
            body: parent.body,
            offset: compose(&parent.offset, &raw.offset),
        })
    }

    /// Lenient lookup of a bare name: a body or ground.
    fn resolve_loose(&self, name: &str, depth: usize) -> Option<ResolvedFrame> {
        let n = name.trim_start_matches("../").trim_start_matches('/');
        if n == GROUND {
            return self.resolve("/ground", depth);
        }
        self.resolve(&format!("/bodyset/{n}"), depth)
    }

    /// Resolves the socket `socket` (text of element `at`) as seen from `owner`.
    pub(super) fn socket_frame(
        &self,
        ctx: &Ctx,
        at: Node,
        owner: &str,
        socket: &str,
    ) -> Result<ResolvedFrame, OsimError> {
        if socket.is_empty() {
            return Err(ctx.err(
                at,
                "empty frame socket: name a frame such as /bodyset/femur",
            ));
        }
        let p = join_path(owner, socket);
        self.resolve(&p, 0)
            .or_else(|| self.resolve_loose(socket, 0))
            .ok_or_else(|| {
                let chain = self
                    .frames
                    .get(&p)
                    .map(|r| {
                        format!(
                            " (frame {} at line {} has parent '{}', which is not a body or frame)",
                            r.element, r.line, r.parent
                        )
                    })
                    .unwrap_or_default();
                ctx.err(
                    at,
                    format!(
                        "unknown socket '{socket}': no body or PhysicalOffsetFrame at {p}{chain}"
                    ),
                )
            })
    }
}

/// Collects the wrap objects and meshes attached directly to frame element `n` at `owner`.
pub(super) fn collect_wraps_and_meshes<'a, 'i>(
    n: Node<'a, 'i>,
    owner: &str,
    wraps: &mut Vec<(Node<'a, 'i>, String)>,
    meshes: &mut Vec<(Node<'a, 'i>, String)>,
) {
    if let Some(objs) = child(n, "WrapObjectSet").and_then(|s| child(s, "objects")) {
        for w in elements(objs) {
            wraps.push((w, owner.to_string()));
        }
    }
    if let Some(ag) = child(n, "attached_geometry") {
        for g in elements(ag) {
            if tag(g) == "Mesh" {
                meshes.push((g, owner.to_string()));
            }
        }
    }
}
