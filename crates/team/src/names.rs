//! Enums spelt by name in text (the rules file, traces, replays): one error for a name none
//! of them has.

use crate::error::TeamError;

/// `text`, which is none of `all`'s names, as an error naming `kind` and every name.
pub(crate) fn unknown_name<T: Copy>(
    kind: &'static str,
    all: &[T],
    name: fn(T) -> &'static str,
    text: String,
) -> TeamError {
    TeamError::UnknownName {
        kind,
        name: text,
        known: all.iter().map(|&t| name(t)).collect::<Vec<_>>().join(", "),
    }
}
