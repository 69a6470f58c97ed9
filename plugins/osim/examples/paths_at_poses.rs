//! Times Paleomech's muscle lengths + moment arms of every muscle about every coordinate of an
//! OpenSim model at the poses of a JSON file (`{"coordinates": [...], "poses": [[q...], ...]}`,
//! SI units, model coordinate names), and prints the seconds and a checksum as JSON.
//! Used by `benches/opensim_paths.py`, which times OpenSim on the same poses and prints the ratio.
//!
//! `cargo run --release -p paleomech-osim --example paths_at_poses -- MODEL.osim POSES.json`

use std::time::Instant;

use paleomech_engine::paths::{PathModel, WrapHistory};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let [_, model_path, poses_path] = args.as_slice() else {
        return Err("usage: paths_at_poses MODEL.osim POSES.json".into());
    };
    let model = paleomech_osim::import_osim(model_path.as_ref())?.model;
    let doc: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(poses_path)?)?;
    let names: Vec<String> = serde_json::from_value(doc["coordinates"].clone())?;
    let index: Vec<usize> = names
        .iter()
        .map(|n| {
            model
                .coordinate_index(n)
                .ok_or_else(|| format!("{poses_path}: unknown coordinate '{n}'"))
        })
        .collect::<Result<_, _>>()?;
    let poses: Vec<Vec<f64>> = serde_json::from_value(doc["poses"].clone())?;
    let qs: Vec<Vec<f64>> = poses
        .iter()
        .map(|p| {
            let mut q = model.default_coordinates();
            for (k, v) in index.iter().zip(p) {
                q[*k] = *v;
            }
            q
        })
        .collect();
    let pm = PathModel::new(&model)?;
    let mut history = WrapHistory::new(&pm);
    let start = Instant::now();
    let mut checksum = 0.0;
    for q in &qs {
        for r in pm.evaluate(q, &mut history) {
            checksum += r.length + r.moment_arms.iter().sum::<f64>();
        }
    }
    let seconds = start.elapsed().as_secs_f64();
    println!(
        "{{\"poses\": {}, \"muscles\": {}, \"coordinates\": {}, \"seconds\": {seconds}, \"checksum\": {checksum}}}",
        qs.len(),
        model.muscles.len(),
        model.coordinates.len()
    );
    Ok(())
}
