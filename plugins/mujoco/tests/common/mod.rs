//! Shared by the MuJoCo plugin's tests: replacing a generated section of a Markdown document.

use std::path::Path;

/// Replaces the section of the Markdown file at `path` that starts with the line `heading` (up
/// to the next `## ` heading) with `heading`'s `text` (which starts with the heading), or
/// appends it when the file has no such section; creates the file when missing.
pub fn replace_section(path: &Path, heading: &str, text: &str) {
    let old = std::fs::read_to_string(path).unwrap_or_default();
    let (head, rest) = match old.find(heading) {
        Some(i) => {
            let tail = &old[i + heading.len()..];
            let rest = tail
                .find("\n## ")
                .map_or(String::new(), |e| tail[e..].to_string());
            (old[..i].trim_end().to_string(), rest)
        }
        None => (old.trim_end().to_string(), String::new()),
    };
    std::fs::write(
        path,
        format!("{head}\n\n{}{rest}", text.trim_end().to_string() + "\n"),
    )
    .unwrap();
}
