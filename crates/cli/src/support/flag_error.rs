//! A flag's bad value as one line naming the flag, as every other mistake is reported
//! (`error: --blue: "robots" is not one of hymas, simple`), rather than clap's paragraph.

use clap::error::{ContextKind, ContextValue, ErrorKind};

/// The one-line message for a bad value of a flag, or `None` for other parse errors
/// (an unknown flag, `--help`), which clap reports itself.
pub(crate) fn one_line(error: &clap::Error) -> Option<String> {
    if !matches!(
        error.kind(),
        ErrorKind::InvalidValue | ErrorKind::ValueValidation
    ) {
        return None;
    }
    let text = |kind| match error.get(kind) {
        Some(ContextValue::String(text)) => Some(text.clone()),
        _ => None,
    };
    // "--blue <BLUE>" names the flag as its first word.
    let flag = text(ContextKind::InvalidArg)?;
    let flag = flag.split_whitespace().next().unwrap_or(&flag).to_owned();
    let value = text(ContextKind::InvalidValue).unwrap_or_default();
    let why = match (
        error.get(ContextKind::ValidValue),
        std::error::Error::source(error),
    ) {
        (Some(ContextValue::Strings(valid)), _) => {
            format!("{value:?} is not one of {}", valid.join(", "))
        }
        (_, Some(source)) => source.to_string(),
        _ => format!("{value:?} is not a valid value"),
    };
    Some(format!("{flag}: {why}"))
}

#[cfg(test)]
mod tests {
    use clap::Parser;

    use super::*;

    fn line(args: &[&str]) -> Option<String> {
        let error = crate::Cli::try_parse_from(args).expect_err("the flags are bad");
        one_line(&error)
    }

    #[test]
    fn a_value_not_among_the_choices_is_one_line_naming_the_flag_and_the_choices() {
        assert_eq!(
            line(&["hymas", "match", "--blue", "robots"]).as_deref(),
            Some("--blue: \"robots\" is not one of hymas, simple")
        );
        assert_eq!(
            line(&["hymas", "play", "--color", "red"]).as_deref(),
            Some("--color: \"red\" is not one of blue, yellow")
        );
    }

    #[test]
    fn a_value_its_parser_refuses_says_why() {
        assert_eq!(
            line(&["hymas", "match", "--fail", "blue2@30s"]).as_deref(),
            Some("--fail: \"blue2@30s\" is not TEAM:ROBOT@TIME, for example blue:2@30s")
        );
        assert_eq!(
            line(&["hymas", "match", "--seed", "many"]).as_deref(),
            Some("--seed: `many` is not a seed: a whole number from 0 to 9223372036854775807")
        );
    }

    #[test]
    fn other_parse_errors_are_left_to_clap() {
        assert_eq!(line(&["hymas", "match", "--no-such-flag"]), None);
        assert_eq!(line(&["hymas", "--help"]), None);
    }
}
