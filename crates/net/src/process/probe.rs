//! Who listens at a TLS endpoint. zenoh's link to a peer of another team's authority fails
//! in its handshake, so a robot sent to the wrong team's master sees no peer and cannot
//! tell why; a handshake of its own, stopped once the peer has shown its certificate,
//! names who is there and whether the team's authority signed it.

use std::net::{TcpStream, ToSocketAddrs};
use std::sync::{Arc, Mutex, PoisonError};
use std::time::Duration;

use rustls::client::WebPkiServerVerifier;
use rustls::client::danger::{HandshakeSignatureValid, ServerCertVerified, ServerCertVerifier};
use rustls::crypto::CryptoProvider;
use rustls::pki_types::{CertificateDer, ServerName, UnixTime};
use rustls::{CertificateError, DigitallySignedStruct, RootCertStore, SignatureScheme};

use crate::certs::{AgentFiles, Identity};
use crate::error::{NetError, Result};

/// The longest a probe waits for an endpoint to show its certificate.
const PROBE_WAIT: Duration = Duration::from_secs(1);

/// What a TLS endpoint showed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Shown {
    /// The common name of its certificate, if it has one.
    pub common_name: Option<String>,
    /// Whether the team's authority signed it.
    pub ours: bool,
}

/// Records the certificate the server shows and stops the handshake there.
#[derive(Debug)]
struct Recorder {
    team: Arc<WebPkiServerVerifier>,
    provider: Arc<CryptoProvider>,
    shown: Mutex<Option<Shown>>,
}

impl ServerCertVerifier for Recorder {
    fn verify_server_cert(
        &self,
        end_entity: &CertificateDer<'_>,
        intermediates: &[CertificateDer<'_>],
        server_name: &ServerName<'_>,
        ocsp: &[u8],
        now: UnixTime,
    ) -> std::result::Result<ServerCertVerified, rustls::Error> {
        let verdict =
            self.team
                .verify_server_cert(end_entity, intermediates, server_name, ocsp, now);
        // Only the signature decides whose it is; a name or a date the link would also
        // refuse is not this probe's question.
        let foreign = matches!(
            verdict,
            Err(rustls::Error::InvalidCertificate(
                CertificateError::UnknownIssuer | CertificateError::BadSignature
            ))
        );
        let common_name = x509_parser::parse_x509_certificate(end_entity)
            .ok()
            .and_then(|(_, cert)| {
                let name = cert.subject().iter_common_name().next()?.as_str().ok()?;
                Some(name.to_owned())
            });
        *self.shown.lock().unwrap_or_else(PoisonError::into_inner) = Some(Shown {
            common_name,
            ours: !foreign,
        });
        Err(rustls::Error::General(
            "the probe has seen the certificate".into(),
        ))
    }

    fn verify_tls12_signature(
        &self,
        _: &[u8],
        _: &CertificateDer<'_>,
        _: &DigitallySignedStruct,
    ) -> std::result::Result<HandshakeSignatureValid, rustls::Error> {
        Err(verifies_nothing())
    }

    fn verify_tls13_signature(
        &self,
        _: &[u8],
        _: &CertificateDer<'_>,
        _: &DigitallySignedStruct,
    ) -> std::result::Result<HandshakeSignatureValid, rustls::Error> {
        Err(verifies_nothing())
    }

    fn supported_verify_schemes(&self) -> Vec<SignatureScheme> {
        self.provider
            .signature_verification_algorithms
            .supported_schemes()
    }
}

/// The probe stops at the certificate: it checks no signature of the handshake.
fn verifies_nothing() -> rustls::Error {
    rustls::Error::General("the probe verifies no handshake signature".into())
}

/// The certificate shown at `endpoint` (`tls/HOST:PORT`), judged against the authority of
/// `files`; `None` when nothing there shows one (not listening, not TLS, too slow).
pub fn shown_at(endpoint: &str, files: &AgentFiles) -> Option<Shown> {
    let address = endpoint.strip_prefix("tls/")?;
    let address = address.split(['?', '#']).next()?;
    let (host, _) = address.rsplit_once(':')?;
    let host = host.trim_start_matches('[').trim_end_matches(']');
    let name = ServerName::try_from(host.to_owned()).ok()?;
    let target = address.to_socket_addrs().ok()?.next()?;
    let pem = std::fs::read(files.ca()).ok()?;
    let (_, ca) = x509_parser::pem::parse_x509_pem(&pem).ok()?;
    let mut roots = RootCertStore::empty();
    roots.add(CertificateDer::from(ca.contents)).ok()?;
    // zenoh's TLS link runs on ring too; its lack of post-quantum key exchange (the
    // deprecation) does not matter to a handshake that only reads a certificate.
    #[allow(deprecated)]
    let provider = Arc::new(rustls::crypto::ring::default_provider());
    let team = WebPkiServerVerifier::builder_with_provider(Arc::new(roots), provider.clone())
        .build()
        .ok()?;
    let recorder = Arc::new(Recorder {
        team,
        provider: provider.clone(),
        shown: Mutex::new(None),
    });
    let config = rustls::ClientConfig::builder_with_provider(provider)
        .with_safe_default_protocol_versions()
        .ok()?
        .dangerous()
        .with_custom_certificate_verifier(recorder.clone())
        .with_no_client_auth();
    let mut tls = rustls::ClientConnection::new(Arc::new(config), name).ok()?;
    let mut stream = TcpStream::connect_timeout(&target, PROBE_WAIT).ok()?;
    stream.set_read_timeout(Some(PROBE_WAIT)).ok()?;
    stream.set_write_timeout(Some(PROBE_WAIT)).ok()?;
    while tls.is_handshaking() && tls.complete_io(&mut stream).is_ok() {}
    recorder
        .shown
        .lock()
        .unwrap_or_else(PoisonError::into_inner)
        .take()
}

/// Refuses a process of `files`' team whose `connect` endpoints, none of which opened a
/// link, show another team's certificate or one of another authority, naming it.
///
/// # Errors
///
/// [`NetError::Refused`], naming the endpoint and whom its certificate names.
pub fn refuse_foreign(files: &AgentFiles, connect: &[String]) -> Result<()> {
    let team = &files.identity.team;
    for endpoint in connect {
        let Some(shown) = shown_at(endpoint, files) else {
            continue;
        };
        let name = shown.common_name.as_deref().unwrap_or("no common name");
        let of = Identity::from_common_name(name);
        if let Some(of) = of.as_ref().filter(|of| of.team != *team) {
            return Err(NetError::Refused(format!(
                "this process is {team}'s, but {endpoint} is {of} ({name}), whose authority \
                 refuses {team}'s certificates: check --color, --tls and --connect"
            )));
        }
        if !shown.ours {
            return Err(NetError::Refused(format!(
                "{endpoint} shows a certificate ({name}) that the authority of {} did not \
                 sign, and refuses this one: the team's certificates must all come from one \
                 `hymas certs init`",
                files.ca().display()
            )));
        }
    }
    Ok(())
}
