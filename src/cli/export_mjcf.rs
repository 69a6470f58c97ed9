//! `paleomech export-mjcf MODEL -o FILE.xml [--meshes DIR] [--poses N]`: writes a scene's model (or an
//! imported `.osim`) as a MuJoCo MJCF document (`paleomech_mujoco::export_mjcf`), its bone meshes
//! as STL files (by default in `<stem>_meshes/` beside the document), and prints every
//! approximation with its measured length error.

use std::path::{Path, PathBuf};

use clap::Args;

use super::model_source::load_model_source;
use super::{CliError, write_atomically};

/// Arguments of `paleomech export-mjcf`.
#[derive(Debug, Args)]
pub struct ExportMjcfArgs {
    /// A scene folder (with scene.rhai), a .rhai file, an OpenSim .osim model or an MJCF .xml model.
    pub scene: PathBuf,
    /// The MJCF file to write.
    #[arg(short = 'o', long = "out", value_name = "FILE.xml")]
    pub out: PathBuf,
    /// Folder for the STL meshes (default: `<stem>_meshes` beside the MJCF file).
    #[arg(long = "meshes", value_name = "DIR")]
    pub meshes: Option<PathBuf>,
    /// Uniform poses (besides the default pose) the approximations are measured at.
    #[arg(long = "poses", value_name = "N", default_value_t = paleomech_mujoco::export::MEASUREMENT_POSES)]
    pub poses: usize,
}

/// Runs `paleomech export-mjcf`.
pub fn export_mjcf_command(args: &ExportMjcfArgs) -> Result<(), CliError> {
    if args.out.is_dir() {
        return Err(CliError::user(format!(
            "-o {} is a folder; give a file path such as out/model.xml",
            args.out.display()
        )));
    }
    let loaded = load_model_source(&args.scene)?;
    let model = &loaded.scene.model;
    let out_dir = match args.out.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let stem = args
        .out
        .file_stem()
        .map_or_else(|| "model".into(), |s| s.to_string_lossy().into_owned());
    let mesh_dir = args
        .meshes
        .clone()
        .unwrap_or_else(|| out_dir.join(format!("{stem}_meshes")));
    let reference = mesh_reference(&mesh_dir, &out_dir);
    let options = paleomech_mujoco::ExportOptions {
        mesh_folder: Some(reference.clone()),
        poses: args.poses,
        ..paleomech_mujoco::ExportOptions::default()
    };
    let export = paleomech_mujoco::export_mjcf(model, &options)
        .map_err(|e| CliError::user(format!("{}: {e}", args.scene.display())))?;
    for m in &export.meshes {
        let name = Path::new(&m.path)
            .file_name()
            .map(PathBuf::from)
            .unwrap_or_default();
        let path = mesh_dir.join(name);
        write_atomically(&path, &m.bytes)
            .map_err(|e| CliError::user(format!("cannot write {}: {e}", path.display())))?;
    }
    write_atomically(&args.out, export.xml.as_bytes())
        .map_err(|e| CliError::user(format!("cannot write {}: {e}", args.out.display())))?;
    let joints: usize = export
        .kinematics
        .bodies
        .iter()
        .map(|b| b.joints.len())
        .sum();
    println!(
        "wrote {} ({} bodies, {} joints, {} equalities, {} tendons, {} meshes)",
        args.out.display(),
        export.kinematics.bodies.len(),
        joints,
        export.kinematics.equalities.len(),
        export.equivalent.muscles.len(),
        export.meshes.len()
    );
    if export.approximations.is_empty() {
        println!("approximations: none (the geometry is carried exactly)");
    }
    for a in &export.approximations {
        println!(
            "approximation: {}: {}; max |ΔL| {:.3e} m, max |Δr| {:.3e} at {} poses",
            a.element,
            a.rule,
            a.max_length_error,
            a.max_moment_arm_error,
            export.poses.len()
        );
    }
    Ok(())
}

/// How the MJCF file names the mesh folder `dir`: relative to the MJCF file's folder `out_dir`
/// when `dir` is given relative and lies inside it, otherwise absolute.
fn mesh_reference(dir: &Path, out_dir: &Path) -> String {
    if let Ok(rel) = dir.strip_prefix(out_dir) {
        return rel.to_string_lossy().into_owned();
    }
    let abs = if dir.is_absolute() {
        dir.to_path_buf()
    } else {
        std::env::current_dir()
            .map(|c| c.join(dir))
            .unwrap_or_else(|_| dir.to_path_buf())
    };
    abs.to_string_lossy().into_owned()
}

#[cfg(test)]
mod tests {
    use super::mesh_reference;
    use std::path::Path;

    #[test]
    fn mesh_folders_inside_the_output_folder_are_relative() {
        assert_eq!(
            mesh_reference(Path::new("out/m_meshes"), Path::new("out")),
            "m_meshes"
        );
        assert!(mesh_reference(Path::new("/x/meshes"), Path::new("out")).starts_with("/x"));
    }
}
