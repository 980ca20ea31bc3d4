//! `hymas serve` end to end, through the real binary: its flags refuse bad values with one
//! clear error, and the server it starts answers only to its own host names and to the
//! names given with `--allow-host`, and opens replays only with its token.

use crate::support;

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::process::{Child, Command, Stdio};

use support::{hymas, text};

#[test]
fn bad_flags_are_one_clear_error_each() {
    let cases: [(&[&str], &str); 4] = [
        (
            &["serve", "--replays", "/no/such/folder"],
            "error: --replays: the replays folder /no/such/folder cannot be used: No such file",
        ),
        (
            &["serve", "--max-replay-bytes", "4gallons"],
            "`4gallons` is not a size",
        ),
        (
            &["serve", "--replay-time-limit", "0"],
            "outside the accepted range",
        ),
        (
            &["serve", "--allow-host", "a b", "--port", "0"],
            "error: --allow-host: \"a b\" is not a host name",
        ),
    ];
    for (args, says) in cases {
        let output = hymas(args);
        let stderr = text(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(!stderr.contains("panicked"), "{stderr}");
        assert!(stderr.contains(says), "{args:?}: {stderr}");
    }
}

/// `hymas serve` on a free port; kills it on drop.
struct Server {
    child: Child,
    port: u16,
    token: String,
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn serve(args: &[&str]) -> Server {
    let mut child = Command::new(env!("CARGO_BIN_EXE_hymas"))
        .args(["serve", "--port", "0"])
        .args(args)
        .stderr(Stdio::piped())
        .stdout(Stdio::null())
        .spawn()
        .unwrap();
    let mut lines = BufReader::new(child.stderr.take().unwrap()).lines();
    let first = lines.next().unwrap().unwrap();
    let port = first
        .split("http://127.0.0.1:")
        .nth(1)
        .and_then(|rest| rest.split('/').next())
        .and_then(|port| port.parse().ok())
        .unwrap_or_else(|| panic!("no address in {first:?}"));
    let second = lines.next().unwrap().unwrap();
    let token = second
        .rsplit("X-Hymas-Token: ")
        .next()
        .unwrap()
        .trim()
        .to_owned();
    Server { child, port, token }
}

/// A GET with `headers`; the status.
fn get(port: u16, path: &str, headers: &str) -> u16 {
    let mut stream = TcpStream::connect(("127.0.0.1", port)).unwrap();
    write!(
        stream,
        "GET {path} HTTP/1.1\r\n{headers}Connection: close\r\n\r\n"
    )
    .unwrap();
    let mut answer = String::new();
    stream.read_to_string(&mut answer).unwrap();
    answer[9..12].parse().unwrap()
}

#[test]
fn the_server_answers_its_own_and_allowed_names_and_opens_replays_with_its_token() {
    let folder = std::env::temp_dir().join(format!("hymas-serve-test-{}", std::process::id()));
    std::fs::create_dir_all(&folder).unwrap();
    let replay = folder.join("run.jsonl");
    let recorded = hymas(&[
        "match",
        "--minutes",
        "0.02",
        "--record",
        replay.to_str().unwrap(),
    ]);
    assert!(recorded.status.success(), "{}", text(&recorded.stderr));
    let server = serve(&[
        "--replays",
        folder.to_str().unwrap(),
        "--db",
        folder.join("hymas.db").to_str().unwrap(),
        "--allow-host",
        "tunnel.example",
    ]);
    assert_eq!(server.token.len(), 32, "{}", server.token);
    let port = server.port;
    let own = format!("Host: localhost:{port}\r\n");
    assert_eq!(get(port, "/", &own), 200);
    assert_eq!(get(port, "/", "Host: tunnel.example\r\n"), 200);
    assert_eq!(get(port, "/", "Host: attacker.example\r\n"), 421);
    let open = "/api/replay?path=run.jsonl";
    assert_eq!(get(port, open, &own), 403, "no token");
    let with_token = format!("{own}X-Hymas-Token: {}\r\n", server.token);
    assert_eq!(get(port, open, &with_token), 200);
    drop(server);
    std::fs::remove_dir_all(&folder).unwrap();
}
