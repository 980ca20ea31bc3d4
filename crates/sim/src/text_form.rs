//! The one text form of an enum whose values each have a name: `ALL`, `name()`, `Display`
//! and `FromStr` made from one list by [`text_form!`](crate::text_form), so that what a
//! report prints reads back, and every crate spells a value the same way.

/// Gives the enum `$type` its text form: `$type::ALL` in the listed order, `name()`,
/// `Display` (padded, so that a table's widths apply) and `FromStr`, whose error of type
/// `$error` is made by `$unknown` from the text that is none of the names; or, given the
/// name of what the values are (`text_form!(Mode, "mode", [...])`), an [`UnknownName`].
///
/// ```
/// #[derive(Debug, Clone, Copy, PartialEq)]
/// enum Light {
///     Red,
///     Green,
/// }
/// hymas_sim::text_form!(Light, String, |text| format!("no light {text}"), [
///     Red => "red",
///     Green => "green",
/// ]);
///
/// assert_eq!("green".parse::<Light>(), Ok(Light::Green));
/// assert_eq!(Light::Red.to_string(), "red");
/// assert_eq!(Light::ALL.len(), 2);
/// assert!("blue".parse::<Light>().is_err());
/// ```
#[macro_export]
macro_rules! text_form {
    // An unknown name is an `UnknownName` naming `$kind` and every name.
    ($type:ident, $kind:literal, [$($variant:ident => $name:literal),+ $(,)?]) => {
        $crate::text_form!(
            $type,
            $crate::UnknownName,
            |text| $crate::UnknownName::of($kind, &$type::ALL, $type::name, text),
            [$($variant => $name),+]
        );
    };
    ($type:ident, $error:ty, $unknown:expr, [$($variant:ident => $name:literal),+ $(,)?]) => {
        impl $type {
            /// Every value, in the order of its names' list.
            pub const ALL: [$type; [$($name),+].len()] = [$($type::$variant),+];

            /// The value's name: its text form in every command, file and report.
            pub const fn name(self) -> &'static str {
                match self {
                    $($type::$variant => $name),+
                }
            }
        }

        impl ::std::fmt::Display for $type {
            fn fmt(&self, f: &mut ::std::fmt::Formatter<'_>) -> ::std::fmt::Result {
                f.pad(self.name())
            }
        }

        impl ::std::str::FromStr for $type {
            type Err = $error;
            fn from_str(text: &str) -> ::std::result::Result<Self, $error> {
                $type::ALL
                    .into_iter()
                    .find(|value| value.name() == text)
                    .ok_or_else(|| ($unknown)(text.to_owned()))
            }
        }
    };
}

/// A name that is none of an enum's text forms, naming what it was of and every name.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown {kind} \"{name}\"; the {kind}s are {known}")]
pub struct UnknownName {
    /// What the name was of (a mode, a referee).
    pub kind: &'static str,
    /// The name.
    pub name: String,
    /// Every name it could have been, comma-separated.
    pub known: String,
}

impl UnknownName {
    /// `text`, which is none of `all`'s names, as an error naming `kind` and every name.
    pub fn of<T: Copy>(
        kind: &'static str,
        all: &[T],
        name: fn(T) -> &'static str,
        text: String,
    ) -> Self {
        Self {
            kind,
            name: text,
            known: all.iter().map(|&t| name(t)).collect::<Vec<_>>().join(", "),
        }
    }
}
