//! Who may talk to the viewer. The server listens on this machine only, but any web page the
//! user visits can send requests to it: through DNS rebinding (a name of the attacker's that
//! resolves to 127.0.0.1), a cross-origin form, or a WebSocket. Three checks close those:
//!
//! - the `Host` header must name this server (`127.0.0.1:P`, `localhost:P`, `[::1]:P`, or
//!   a name allowed with [`crate::Viewer::allow_host`]), else 421;
//! - a request carrying an `Origin` must come from that same host, else 403;
//! - whatever opens a file or starts work needs the server's random token, which only its
//!   own page receives (a page of another origin cannot read it), else 403.

use axum::extract::{Request, State};
use axum::http::{HeaderMap, HeaderName, HeaderValue, header};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};

use crate::error::{Result, ViewerError};

/// The header that carries the token on HTTP requests.
pub const TOKEN_HEADER: &str = "x-hymas-token";

/// The names this server answers to on its port.
#[derive(Debug, Clone)]
pub(crate) struct HostCheck {
    pub port: u16,
    /// Extra names, lower case, with or without a port.
    pub extra: Vec<String>,
}

impl HostCheck {
    fn allows(&self, host: &str) -> bool {
        let host = host.to_ascii_lowercase();
        let port = self.port;
        let with_port = |name: &str| host == format!("{name}:{port}");
        ["127.0.0.1", "localhost", "[::1]"]
            .into_iter()
            .any(with_port)
            || self
                .extra
                .iter()
                .any(|name| host == *name || with_port(name))
    }

    fn describe(&self) -> String {
        let port = self.port;
        let mut names: Vec<String> = ["127.0.0.1", "localhost", "[::1]"]
            .iter()
            .map(|name| format!("{name}:{port}"))
            .collect();
        names.extend(self.extra.iter().cloned());
        names.join(", ")
    }
}

/// A name for `--allow-host`: a host name or address, optionally with a port.
pub(crate) fn check_host_name(name: &str) -> Result<String> {
    let valid = !name.is_empty()
        && name.len() <= 255
        && name
            .bytes()
            .all(|b| b.is_ascii_alphanumeric() || b".-:[]_".contains(&b));
    if valid {
        Ok(name.to_ascii_lowercase())
    } else {
        Err(ViewerError::BadRequest(format!(
            "{name:?} is not a host name (letters, digits, '.', '-', '_', and ':PORT' or an \
             [IPv6] address)"
        )))
    }
}

/// Refuses, with 421, a request whose `Host` (or absolute URI) is not this server's.
pub(crate) async fn check_host(
    State(check): State<HostCheck>,
    request: Request,
    next: Next,
) -> Response {
    let header = request
        .headers()
        .get(header::HOST)
        .map(|h| h.to_str().unwrap_or(""));
    let authority = request.uri().authority().map(|a| a.as_str());
    let named: Vec<&str> = header.into_iter().chain(authority).collect();
    if !named.is_empty() && named.iter().all(|host| check.allows(host)) {
        let mut response = next.run(request).await;
        harden(response.headers_mut());
        response
    } else {
        let mut response = ViewerError::WrongHost {
            allowed: check.describe(),
        }
        .into_response();
        harden(response.headers_mut());
        response
    }
}

/// Headers that keep the page out of frames and its files from being sniffed as another
/// type.
fn harden(headers: &mut HeaderMap) {
    let set = |headers: &mut HeaderMap, name: HeaderName, value: &'static str| {
        headers.insert(name, HeaderValue::from_static(value));
    };
    set(headers, header::X_CONTENT_TYPE_OPTIONS, "nosniff");
    set(headers, header::X_FRAME_OPTIONS, "DENY");
    set(headers, header::REFERRER_POLICY, "no-referrer");
    set(
        headers,
        header::CONTENT_SECURITY_POLICY,
        "default-src 'self'; frame-ancestors 'none'",
    );
}

/// Whether the request's `Origin`, if it has one, is the host it was sent to. Browsers send
/// `Origin` on every WebSocket and cross-origin request; a program without one is no page.
pub(crate) fn same_origin(headers: &HeaderMap) -> Result<()> {
    let Some(origin) = headers.get(header::ORIGIN) else {
        return Ok(());
    };
    let host = headers
        .get(header::HOST)
        .and_then(|h| h.to_str().ok())
        .unwrap_or("");
    let origin = origin.to_str().unwrap_or("").to_ascii_lowercase();
    let host = host.to_ascii_lowercase();
    if !host.is_empty()
        && (origin == format!("http://{host}") || origin == format!("https://{host}"))
    {
        Ok(())
    } else {
        Err(ViewerError::WrongOrigin)
    }
}

/// Same origin, and the token in [`TOKEN_HEADER`].
pub(crate) fn require_token(headers: &HeaderMap, token: &str) -> Result<()> {
    same_origin(headers)?;
    let given = headers.get(TOKEN_HEADER).and_then(|h| h.to_str().ok());
    check_token(given, token)
}

/// The token compared in time independent of where it differs.
pub(crate) fn check_token(given: Option<&str>, token: &str) -> Result<()> {
    let Some(given) = given else {
        return Err(ViewerError::MissingToken);
    };
    let differ = given.len() != token.len()
        || given
            .bytes()
            .zip(token.bytes())
            .fold(0u8, |acc, (a, b)| acc | (a ^ b))
            != 0;
    if differ {
        Err(ViewerError::MissingToken)
    } else {
        Ok(())
    }
}

/// A fresh random token: 128 bits from the operating system, in hex.
pub(crate) fn new_token() -> Result<String> {
    let mut bytes = [0u8; 16];
    getrandom::fill(&mut bytes).map_err(|e| {
        ViewerError::Server(std::io::Error::other(format!(
            "no randomness for the viewer's token: {e}"
        )))
    })?;
    Ok(bytes.iter().map(|b| format!("{b:02x}")).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_server_answers_to_its_own_names_and_the_allowed_ones() {
        let check = HostCheck {
            port: 8000,
            extra: vec!["viewer.lab".into(), "localhost:9000".into()],
        };
        for host in [
            "127.0.0.1:8000",
            "LOCALHOST:8000",
            "[::1]:8000",
            "viewer.lab",
            "viewer.lab:8000",
            "localhost:9000",
        ] {
            assert!(check.allows(host), "{host}");
        }
        for host in [
            "attacker.example:8000",
            "127.0.0.1",
            "localhost:8001",
            "127.0.0.1:80",
            "viewer.lab:1",
            "",
        ] {
            assert!(!check.allows(host), "{host}");
        }
        assert!(check_host_name("my-box.local:9000").is_ok());
        assert!(check_host_name("a b").is_err());
        assert!(check_host_name("").is_err());
    }

    #[test]
    fn tokens_are_random_and_compared_whole() {
        let token = new_token().unwrap();
        assert_eq!(token.len(), 32);
        assert_ne!(token, new_token().unwrap());
        assert!(check_token(Some(&token), &token).is_ok());
        assert!(check_token(Some(&token[..31]), &token).is_err());
        assert!(check_token(None, &token).is_err());
        let mut other = token.clone().into_bytes();
        other[31] = if other[31] == b'0' { b'1' } else { b'0' };
        assert!(check_token(Some(std::str::from_utf8(&other).unwrap()), &token).is_err());
    }
}
