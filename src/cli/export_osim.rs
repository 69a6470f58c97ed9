//! `paleomech export-osim MODEL -o FILE.osim`: writes a scene's model (or a re-imported `.osim`)
//! as an OpenSim 4.6 document (`paleomech_osim::export_osim`). A mesh inside the written file's
//! folder is referenced relative to it; any other mesh by its absolute path (symbolic links
//! resolved). OpenSim 4.6 does not resolve a `..` in a mesh path against the model's folder (it
//! found such meshes only when run from the model's folder), so no reference climbs out of it.

use std::path::{Component, Path, PathBuf};

use clap::Args;

use super::model_source::load_model_source;
use super::{CliError, write_atomically};

/// Arguments of `paleomech export-osim`.
#[derive(Debug, Args)]
pub struct ExportOsimArgs {
    /// A scene folder (with scene.rhai), a .rhai file, an OpenSim .osim model or an MJCF .xml model.
    pub scene: PathBuf,
    /// The .osim file to write.
    #[arg(short = 'o', long = "out", value_name = "FILE.osim")]
    pub out: PathBuf,
}

/// Runs `paleomech export-osim`.
pub fn export_osim_command(args: &ExportOsimArgs) -> Result<(), CliError> {
    if args.out.is_dir() {
        return Err(CliError::user(format!(
            "-o {} is a folder; give a file path such as out/model.osim",
            args.out.display()
        )));
    }
    let loaded = load_model_source(&args.scene)?;
    let mut model = loaded.scene.model;
    let parent = match args.out.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    // The folder is created as `write_atomically` would, so that it can be resolved.
    let out_dir = std::fs::create_dir_all(parent)
        .and_then(|()| physical(parent))
        .map_err(|e| {
            CliError::user(format!(
                "cannot write {}: cannot create or resolve its folder {} ({e})",
                args.out.display(),
                parent.display()
            ))
        })?;
    for b in &mut model.bodies {
        // A mesh that was not found keeps its declared name (OpenSim then searches for it).
        for m in b.meshes.iter_mut().filter(|m| m.path.is_file()) {
            let mesh = physical(&m.path).map_err(|e| {
                CliError::user(format!("cannot resolve mesh {}: {e}", m.path.display()))
            })?;
            m.declared = mesh_reference(&mesh, &out_dir)
                .to_string_lossy()
                .into_owned();
        }
    }
    let text = paleomech_osim::export_osim(&model);
    write_atomically(&args.out, text.as_bytes())
        .map_err(|e| CliError::user(format!("cannot write {}: {e}", args.out.display())))?;
    println!(
        "wrote {} ({} bodies, {} joints, {} coordinates, {} muscles)",
        args.out.display(),
        model.bodies.len(),
        model.joints.len(),
        model.coordinates.len(),
        model.muscles.len()
    );
    Ok(())
}

/// `p` as the file system sees it: absolute, with `.`, `..` and symbolic links resolved (a
/// lexical `..` is wrong when a folder on the way is a link, e.g. a linked `/tmp`).
fn physical(p: &Path) -> std::io::Result<PathBuf> {
    std::fs::canonicalize(p)
}

/// How the written model names `mesh` (absolute, physical): relative to `out_dir` (absolute,
/// physical) when it lies inside it, otherwise the absolute path.
fn mesh_reference(mesh: &Path, out_dir: &Path) -> PathBuf {
    let rel = relative_to(mesh, out_dir);
    if rel.components().any(|c| matches!(c, Component::ParentDir)) {
        mesh.to_path_buf()
    } else {
        rel
    }
}

/// The path of `target` relative to folder `base` (both absolute and normalised).
fn relative_to(target: &Path, base: &Path) -> PathBuf {
    let t: Vec<Component> = target.components().collect();
    let b: Vec<Component> = base.components().collect();
    let common = t.iter().zip(&b).take_while(|(x, y)| x == y).count();
    let mut rel = PathBuf::new();
    for _ in common..b.len() {
        rel.push("..");
    }
    for c in &t[common..] {
        rel.push(c);
    }
    rel
}

#[cfg(test)]
mod tests {
    use super::{mesh_reference, relative_to};
    use std::path::Path;

    #[test]
    fn relative_paths_climb_to_the_common_folder() {
        assert_eq!(
            relative_to(Path::new("/a/b/c/m.obj"), Path::new("/a/x/y")),
            Path::new("../../b/c/m.obj")
        );
        assert_eq!(
            relative_to(Path::new("/a/m.obj"), Path::new("/a")),
            Path::new("m.obj")
        );
    }

    #[test]
    fn meshes_outside_the_output_folder_are_named_absolutely() {
        assert_eq!(
            mesh_reference(Path::new("/check/s/m.obj"), Path::new("/tmp/x")),
            Path::new("/check/s/m.obj")
        );
        assert_eq!(
            mesh_reference(Path::new("/work/s/m.obj"), Path::new("/work/out")),
            Path::new("/work/s/m.obj")
        );
        assert_eq!(
            mesh_reference(
                Path::new("/work/out/Geometry/m.obj"),
                Path::new("/work/out")
            ),
            Path::new("Geometry/m.obj")
        );
    }
}
