//! Enums spelt by name in text (the rules file, traces, replays): one lookup for all.

use crate::error::TeamError;

/// The one of `all` whose `name` is `text`, or an error naming `kind` and every name.
pub(crate) fn from_name<T: Copy>(
    kind: &'static str,
    all: &[T],
    name: fn(T) -> &'static str,
    text: &str,
) -> Result<T, TeamError> {
    all.iter()
        .copied()
        .find(|&t| name(t) == text)
        .ok_or_else(|| TeamError::UnknownName {
            kind,
            name: text.to_owned(),
            known: all.iter().map(|&t| name(t)).collect::<Vec<_>>().join(", "),
        })
}
