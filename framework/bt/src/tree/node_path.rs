//! [`NodePath`]: a node's path (`Main/Sequence[0]/Script[1]`), a slice of one text that holds
//! every path of its tree.
//!
//! A tree of a thousand nodes kept a thousand path strings, one allocation and one free each;
//! the builder writes every path into one buffer instead ([`PathBuffer`]) and each node's
//! [`NodePath`] shares it.

use std::fmt;
use std::ops::{Deref, Range};
use std::sync::Arc;

/// A node's path: reads as a `&str` (`Deref`, `as_str`) and compares with `str`, `&str` and
/// `String`; cloning it shares the text.
#[derive(Clone)]
pub struct NodePath {
    text: Arc<str>,
    range: Range<usize>,
}

impl NodePath {
    /// The path.
    pub fn as_str(&self) -> &str {
        // An observer reads a path per status change, so this skips `str::get`'s two
        // character-boundary checks (a sixth of a traced tick's cost).
        let bytes = self.text.as_bytes().get(self.range.clone()).unwrap_or(&[]);
        // SAFETY: `range` is private and only ever `0..len` of its own text (`from`,
        // `default`) or a range `PathBuffer` recorded as the buffer's length before and after
        // appending whole strings, so both ends are character boundaries of `text`.
        unsafe { std::str::from_utf8_unchecked(bytes) }
    }
}

impl Default for NodePath {
    /// The empty path.
    fn default() -> NodePath {
        NodePath {
            text: Arc::from(""),
            range: 0..0,
        }
    }
}

impl From<&str> for NodePath {
    fn from(text: &str) -> NodePath {
        NodePath {
            text: Arc::from(text),
            range: 0..text.len(),
        }
    }
}

impl Deref for NodePath {
    type Target = str;
    fn deref(&self) -> &str {
        self.as_str()
    }
}

impl AsRef<str> for NodePath {
    fn as_ref(&self) -> &str {
        self.as_str()
    }
}

impl PartialEq for NodePath {
    fn eq(&self, other: &NodePath) -> bool {
        self.as_str() == other.as_str()
    }
}

impl Eq for NodePath {}

impl PartialEq<str> for NodePath {
    fn eq(&self, other: &str) -> bool {
        self.as_str() == other
    }
}

impl PartialEq<&str> for NodePath {
    fn eq(&self, other: &&str) -> bool {
        self.as_str() == *other
    }
}

impl PartialEq<String> for NodePath {
    fn eq(&self, other: &String) -> bool {
        self.as_str() == other.as_str()
    }
}

impl PartialEq<NodePath> for String {
    fn eq(&self, other: &NodePath) -> bool {
        self.as_str() == other.as_str()
    }
}

impl fmt::Display for NodePath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl fmt::Debug for NodePath {
    /// As the string's `Debug` (quoted).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Debug::fmt(self.as_str(), f)
    }
}

/// The paths of a tree being built: one text, and where each node's path is in it.
#[derive(Default)]
pub(crate) struct PathBuffer {
    text: String,
}

impl PathBuffer {
    /// Appends `text` (a tree's name, the root of its paths); returns where it is.
    pub fn root(&mut self, text: &str) -> Range<usize> {
        let start = self.text.len();
        self.text.push_str(text);
        start..self.text.len()
    }

    /// Appends `{parent}/{label}[{index}]`, `parent` being a path already in the buffer, and
    /// returns where it is; written without the formatting machinery (a tree builds one per
    /// node, and `format!` was a fifth of a plain tree's load).
    pub fn child(&mut self, parent: Range<usize>, label: &str, index: usize) -> Range<usize> {
        let mut digits = [0u8; 20];
        let mut at = digits.len();
        let mut n = index;
        loop {
            at -= 1;
            digits[at] = b'0' + (n % 10) as u8;
            n /= 10;
            if n == 0 {
                break;
            }
        }
        let start = self.text.len();
        self.text.extend_from_within(parent);
        self.text.push('/');
        self.text.push_str(label);
        self.text.push('[');
        // ASCII digits are UTF-8.
        self.text.extend(
            digits
                .get(at..)
                .unwrap_or(&[])
                .iter()
                .map(|&d| char::from(d)),
        );
        self.text.push(']');
        start..self.text.len()
    }

    /// The finished text, for [`PathBuffer::path`].
    pub fn finish(self) -> Arc<str> {
        Arc::from(self.text)
    }

    /// The path at `range` of the finished `text`.
    pub fn path(text: &Arc<str>, range: Range<usize>) -> NodePath {
        NodePath {
            text: Arc::clone(text),
            range,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{NodePath, PathBuffer};

    #[test]
    fn paths_are_parent_label_and_index() {
        let mut buffer = PathBuffer::default();
        let main = buffer.root("Main");
        let a = buffer.child(main.clone(), "Sequence", 0);
        let b = buffer.child(a.clone(), "x", 1234567);
        let c = buffer.child(0..0, "y", usize::MAX);
        let text = buffer.finish();
        let path = |r| PathBuffer::path(&text, r);
        assert_eq!(path(main), "Main");
        assert_eq!(path(a), "Main/Sequence[0]");
        assert_eq!(path(b.clone()), "Main/Sequence[0]/x[1234567]");
        assert_eq!(path(c).as_str(), format!("/y[{}]", usize::MAX));
        assert_eq!(
            path(b.clone()),
            NodePath::from("Main/Sequence[0]/x[1234567]")
        );
        assert_eq!(
            format!("{} {:?}", path(b.clone()), path(b)),
            "Main/Sequence[0]/x[1234567] \"Main/Sequence[0]/x[1234567]\""
        );
        assert_eq!(NodePath::default(), "");
    }
}
