//! 1-based line and column numbers of byte positions in a text, for messages that point into
//! XML and other text files (OpenSim, MJCF, VTP).

/// The byte offsets where the lines of a text start, for 1-based line and column numbers in
/// O(log lines) per position. `roxmltree::Document::text_pos_at` counts from the start of the
/// text on every call, which made recording a message per element quadratic in the file size
/// (a quarter of the time to import Rajagopal 2016). Same numbers as `text_pos_at`: the row
/// counts '\n' bytes before the position, the column the characters since the last one.
#[derive(Debug, Clone)]
pub struct LineIndex {
    starts: Vec<usize>,
}

impl LineIndex {
    /// The index of `text`.
    pub fn new(text: &str) -> LineIndex {
        let starts = std::iter::once(0)
            .chain(
                text.bytes()
                    .enumerate()
                    .filter(|(_, b)| *b == b'\n')
                    .map(|(i, _)| i + 1),
            )
            .collect();
        LineIndex { starts }
    }

    /// 1-based (line, column) of byte `pos` of `text` (the text the index was built from;
    /// positions past its end count as its end).
    pub fn position(&self, text: &str, pos: usize) -> (u32, u32) {
        let pos = pos.min(text.len());
        let line = self.starts.partition_point(|&s| s <= pos);
        let start = self.starts[line - 1];
        let col = text.get(start..pos).map_or(0, |t| t.chars().count());
        (line as u32, col as u32 + 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use roxmltree::Document;

    /// Every element start of every shipped OpenSim model, and a text with CRLF, tabs, multi-byte
    /// characters and no final newline: the index gives `text_pos_at`'s line and column.
    #[test]
    fn line_index_gives_roxmltree_positions() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/data/opensim");
        let mut texts: Vec<String> = std::fs::read_dir(&dir)
            .expect("tests/data/opensim")
            .filter_map(Result::ok)
            .map(|e| e.path())
            .filter(|p| p.extension().is_some_and(|x| x == "osim"))
            .map(|p| std::fs::read_to_string(p).expect("model text"))
            .collect();
        assert!(texts.len() >= 3, "models in {}", dir.display());
        texts.push("<a>\r\n\t<b x=\"é\"/>ü<c>\n\n  <d/></c></a>".to_string());
        let mut checked = 0;
        for text in &texts {
            let doc = Document::parse(text).expect("well-formed");
            let index = LineIndex::new(text);
            for n in doc.descendants() {
                let pos = n.range().start;
                let p = doc.text_pos_at(pos);
                assert_eq!(index.position(text, pos), (p.row, p.col), "byte {pos}");
                checked += 1;
            }
            let end = doc.text_pos_at(text.len() + 5);
            assert_eq!(index.position(text, text.len() + 5), (end.row, end.col));
        }
        assert!(checked > 10_000, "{checked} positions");
    }
}
