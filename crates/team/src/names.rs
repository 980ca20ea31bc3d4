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
    let hymas_sim::UnknownName { kind, name, known } =
        hymas_sim::UnknownName::of(kind, all, name, text);
    TeamError::UnknownName { kind, name, known }
}
