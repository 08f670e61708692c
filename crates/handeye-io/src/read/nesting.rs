//! How deep a YAML or XML text nests, found by a scan of its brackets and tags before any parser
//! sees it. Both parsers recurse (roxmltree overflows the stack at some tens of thousands of nested
//! elements, and YAML's flow collections take time quadratic in their depth before its recursion
//! limit), while every file read here nests a few levels: a station list three, a camera file four,
//! a URDF five or six.

pub use crate::error::MAX_NESTING;
use std::fmt;

/// A text nested deeper than [`MAX_NESTING`]: the 1-based line where it went past.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct TooDeep {
    /// The line.
    pub line: usize,
}

impl fmt::Display for TooDeep {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&crate::error::too_deep_words())
    }
}

impl std::error::Error for TooDeep {}

/// YAML's flow collections (`[`, `{`) counted outside quotes and comments. A bracket in a plain
/// scalar counts too, which only makes a pathological file refused sooner.
pub fn check_yaml_nesting(text: &str) -> Result<(), TooDeep> {
    let (mut depth, mut line) = (0usize, 1usize);
    let mut quote: Option<u8> = None;
    let mut comment = false;
    let mut previous = b'\n';
    let mut bytes = text.bytes().peekable();
    while let Some(b) = bytes.next() {
        if b == b'\n' {
            line += 1;
            comment = false;
        } else if comment {
        } else if let Some(q) = quote {
            if b == q {
                // '' is a quote inside a single-quoted scalar.
                if q == b'\'' && bytes.peek() == Some(&b'\'') {
                    bytes.next();
                } else {
                    quote = None;
                }
            } else if q == b'"' && b == b'\\' {
                bytes.next();
            }
        } else {
            match b {
                b'#' if previous.is_ascii_whitespace() => comment = true,
                b'"' | b'\'' => quote = Some(b),
                b'[' | b'{' => {
                    depth += 1;
                    if depth > MAX_NESTING {
                        return Err(TooDeep { line });
                    }
                }
                b']' | b'}' => depth = depth.saturating_sub(1),
                _ => {}
            }
        }
        previous = b;
    }
    Ok(())
}

/// XML elements counted: a start tag opens one unless it ends in `/>`, an end tag closes one;
/// comments, CDATA, processing instructions and declarations open none.
pub fn check_xml_nesting(text: &str) -> Result<(), TooDeep> {
    let bytes = text.as_bytes();
    let (mut depth, mut line, mut i) = (0usize, 1usize, 0usize);
    // Moves past the first `end` at or after `from`, counting lines; the text's end if there is none.
    let skip_past = |from: usize, end: &[u8], line: &mut usize| -> usize {
        let rest = &bytes[from.min(bytes.len())..];
        let stop = rest
            .windows(end.len())
            .position(|w| w == end)
            .map_or(rest.len(), |p| p + end.len());
        *line += rest[..stop].iter().filter(|&&b| b == b'\n').count();
        from + stop
    };
    while i < bytes.len() {
        match bytes[i] {
            b'\n' => {
                line += 1;
                i += 1;
            }
            b'<' => {
                let rest = &bytes[i..];
                if rest.starts_with(b"<!--") {
                    i = skip_past(i + 4, b"-->", &mut line);
                } else if rest.starts_with(b"<![CDATA[") {
                    i = skip_past(i + 9, b"]]>", &mut line);
                } else if rest.starts_with(b"<?") {
                    i = skip_past(i + 2, b"?>", &mut line);
                } else if rest.starts_with(b"<!") || rest.starts_with(b"</") {
                    if rest.starts_with(b"</") {
                        depth = depth.saturating_sub(1);
                    }
                    i = skip_past(i + 1, b">", &mut line);
                } else {
                    // A start tag: to its `>`, outside the quotes of its attributes.
                    let mut quote: Option<u8> = None;
                    let mut j = i + 1;
                    let mut self_closing = false;
                    while j < bytes.len() {
                        let b = bytes[j];
                        if b == b'\n' {
                            line += 1;
                        }
                        match quote {
                            Some(q) if b == q => quote = None,
                            Some(_) => {}
                            None if b == b'"' || b == b'\'' => quote = Some(b),
                            None if b == b'>' => {
                                self_closing = bytes[j - 1] == b'/';
                                break;
                            }
                            None => {}
                        }
                        j += 1;
                    }
                    if !self_closing {
                        depth += 1;
                        if depth > MAX_NESTING {
                            return Err(TooDeep { line });
                        }
                    }
                    i = j + 1;
                }
            }
            _ => i += 1,
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn real_files_pass_and_deep_ones_are_refused_at_their_line() {
        let urdf = "<?xml version=\"1.0\"?>\n<!-- a <b> c -->\n<robot name=\"r\">\n  <link name=\"a\"/>\n  \
                    <joint name=\"j\" type=\"fixed\"><origin xyz=\"0 0 1\" rpy=\"0 0 0\"/></joint>\n</robot>\n";
        assert_eq!(check_xml_nesting(urdf), Ok(()));
        let at_limit = format!("{}{}", "<a>".repeat(MAX_NESTING), "</a>".repeat(MAX_NESTING));
        assert_eq!(check_xml_nesting(&at_limit), Ok(()));
        let deep = format!("<r>\n{}{}", "<a>".repeat(20_000), "</a>".repeat(20_000));
        assert_eq!(check_xml_nesting(&deep), Err(TooDeep { line: 2 }));
        // Siblings do not add up, and a `>` in an attribute does not end its tag.
        let wide = format!("<r>{}</r>", "<v x=\"a>b\"/><w></w>".repeat(10_000));
        assert_eq!(check_xml_nesting(&wide), Ok(()));

        let yaml =
            "image_width: 640\ncamera_matrix: !!opencv-matrix\n  rows: 3\n  data: [ 1., 0., 3. ]\nname: '[[[[' # [[[\n";
        assert_eq!(check_yaml_nesting(yaml), Ok(()));
        let deep = format!("a: 1\nb: {}{}", "[".repeat(100_000), "]".repeat(100_000));
        assert_eq!(check_yaml_nesting(&deep), Err(TooDeep { line: 2 }));
        let quoted = format!("a: \"{}\\\"\"\nb: '{}'''\n", "[".repeat(100), "{".repeat(100));
        assert_eq!(check_yaml_nesting(&quoted), Ok(()));
    }
}
