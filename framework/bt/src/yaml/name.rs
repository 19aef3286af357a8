//! [`Name`]: a node type or attribute key shared by every node that writes it.
//!
//! A tree file names a handful of node types and ports thousands of times. Each node kept
//! its own `String` of them (two for the type: the file's definition and the node table),
//! and their allocations and frees were most of a load's allocator work; a [`Name`] is an
//! `Arc<str>` handed out by the loader's [`NameTable`], so a thousand `Script` nodes share
//! one `"Script"` and one `"code"`.

use std::borrow::Borrow;
use std::fmt;
use std::ops::Deref;
use std::sync::Arc;

/// An immutable, cheaply cloned string: a node type name or an attribute key. Reads as a
/// `&str` (`Deref`, `as_str`) and compares with `str`, `&str` and `String`.
#[derive(Clone, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Name(Arc<str>);

impl Name {
    /// The text.
    pub fn as_str(&self) -> &str {
        &self.0
    }
}

/// The registry's answer for the last node type a loader looked up: a file's nodes come in
/// runs of one type (a thousand `Script`s) and share their type's [`Name`], so one pointer
/// comparison replaces the registry map's string comparisons. A name from another table (or
/// of another type) is looked up, and remembered in turn.
///
/// The name is remembered by the address of its text, not by a clone (a clone's reference
/// count costs more than the lookup it saves on a file of mixed types): a lookup lives within
/// one load, whose node names all stay alive until it ends, so no other text can take that
/// address meanwhile.
pub(crate) struct LastLookup<'r, T> {
    last: Option<(*const u8, Option<&'r T>)>,
}

impl<'r, T> LastLookup<'r, T> {
    /// Nothing looked up yet.
    pub(crate) fn new() -> Self {
        LastLookup { last: None }
    }

    /// What `lookup` gives for `name`: remembered from the last call when it asked for this
    /// very name.
    pub(crate) fn get(
        &mut self,
        name: &Name,
        lookup: impl FnOnce(&str) -> Option<&'r T>,
    ) -> Option<&'r T> {
        let at = name.0.as_ptr();
        if let Some((last, found)) = self.last
            && std::ptr::eq(last, at)
        {
            return found;
        }
        let found = lookup(name.as_str());
        self.last = Some((at, found));
        found
    }
}

impl Deref for Name {
    type Target = str;
    fn deref(&self) -> &str {
        &self.0
    }
}

impl AsRef<str> for Name {
    fn as_ref(&self) -> &str {
        &self.0
    }
}

impl Borrow<str> for Name {
    fn borrow(&self) -> &str {
        &self.0
    }
}

impl Default for Name {
    /// The empty name.
    fn default() -> Name {
        Name::from("")
    }
}

impl From<&str> for Name {
    fn from(text: &str) -> Name {
        Name(Arc::from(text))
    }
}

impl From<String> for Name {
    fn from(text: String) -> Name {
        Name(Arc::from(text))
    }
}

impl From<Name> for String {
    fn from(name: Name) -> String {
        name.as_str().to_owned()
    }
}

impl PartialEq<str> for Name {
    fn eq(&self, other: &str) -> bool {
        self.as_str() == other
    }
}

impl PartialEq<&str> for Name {
    fn eq(&self, other: &&str) -> bool {
        self.as_str() == *other
    }
}

impl PartialEq<String> for Name {
    fn eq(&self, other: &String) -> bool {
        self.as_str() == other.as_str()
    }
}

impl PartialEq<Name> for str {
    fn eq(&self, other: &Name) -> bool {
        self == other.as_str()
    }
}

impl PartialEq<Name> for &str {
    fn eq(&self, other: &Name) -> bool {
        *self == other.as_str()
    }
}

impl fmt::Display for Name {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl fmt::Debug for Name {
    /// As the string's `Debug` (quoted).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Debug::fmt(&*self.0, f)
    }
}

/// The names one load has handed out, so that the same text gives the same [`Name`].
///
/// A plain list searched from the start: a file uses a few dozen distinct types and keys, and
/// comparing lengths first makes a miss cheap. Past [`NameTable::CAPACITY`] names a new text
/// gets a name of its own (correct, only not shared), so a file of many distinct keys cannot
/// make the search quadratic.
#[derive(Default)]
pub(crate) struct NameTable {
    names: Vec<Name>,
}

impl NameTable {
    /// Most names kept for sharing.
    const CAPACITY: usize = 64;

    /// The name for `text`: the one handed out before, or a new one.
    pub fn get(&mut self, text: &str) -> Name {
        if let Some(name) = self
            .names
            .iter()
            .find(|n| n.len() == text.len() && n.as_str() == text)
        {
            return name.clone();
        }
        let name = Name::from(text);
        if self.names.len() < Self::CAPACITY {
            self.names.push(name.clone());
        }
        name
    }
}

#[cfg(test)]
mod tests {
    use super::{Name, NameTable};

    #[test]
    fn the_table_shares_equal_texts() {
        let mut table = NameTable::default();
        let a = table.get("Script");
        let b = table.get("Script");
        let c = table.get("code");
        assert!(std::sync::Arc::ptr_eq(&a.0, &b.0));
        assert_eq!(a, "Script");
        assert_eq!(c.as_str(), "code");
        assert_ne!(a, c);
        assert_eq!(format!("{a} {c:?}"), "Script \"code\"");
    }

    #[test]
    fn past_its_capacity_the_table_still_gives_the_right_text() {
        let mut table = NameTable::default();
        for i in 0..100 {
            let text = format!("key{i}");
            assert_eq!(table.get(&text), text);
        }
        assert_eq!(table.get("key99"), "key99");
        assert_eq!(Name::default(), "");
    }
}
