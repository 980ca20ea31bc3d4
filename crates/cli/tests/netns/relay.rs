//! A delaying relay between the two hosts, as this kernel has no netem: the robots reach
//! their master (zenoh over TCP) and the world's command port at the field's address on
//! the link, where the relay holds every chunk for the delay before passing it on to the
//! field's loopback; the camera's frames, multicast on the field's loopback, cross the
//! link delayed as unicast and are multicast again on the robots' loopback.

use std::fs::File;
use std::io::{self, Read, Write};
use std::net::{Ipv4Addr, Shutdown, SocketAddr, SocketAddrV4, TcpListener, TcpStream, UdpSocket};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use hymas_league::{listen, sender};
use hymas_net::launch::LaunchPorts;
use nix::sched::{CloneFlags, setns};

use super::hosts::{FIELD_ADDR, ROBOTS_ADDR, TwoHosts};

const VISION_GROUP: Ipv4Addr = Ipv4Addr::new(224, 0, 0, 1);
const POLL: Duration = Duration::from_millis(50);

/// Moves this thread into network namespace `ns`: the sockets it makes from then on are
/// that host's.
fn enter(ns: &str) -> io::Result<()> {
    let file = File::open(format!("/var/run/netns/{ns}"))?;
    setns(&file, CloneFlags::CLONE_NEWNET).map_err(io::Error::from)
}

/// The relay's threads, stopped and joined when dropped.
pub struct Relay {
    stop: Arc<AtomicBool>,
    threads: Arc<Mutex<Vec<JoinHandle<()>>>>,
}

/// What a direction carries: bytes due at an instant.
type Due = (Instant, Vec<u8>);

impl Relay {
    /// Starts the relay for a launch on `ports`, holding everything for `delay`.
    pub fn start(hosts: &TwoHosts, ports: &LaunchPorts, delay: Duration) -> io::Result<Self> {
        let relay = Self {
            stop: Arc::new(AtomicBool::new(false)),
            threads: Arc::new(Mutex::new(Vec::new())),
        };
        for port in ports.masters {
            relay.tcp(&hosts.field, port, delay)?;
        }
        // The camera: field loopback multicast -> the link (delayed) -> robots' loopback.
        let vision = SocketAddrV4::new(VISION_GROUP, ports.vision);
        let robots_in = relay.make_in(&hosts.robots, || {
            UdpSocket::bind(SocketAddrV4::new(ROBOTS_ADDR, 0))
        })?;
        let robots_out = relay.make_in(&hosts.robots, || sender(Ipv4Addr::LOCALHOST))?;
        let crossing = robots_in.local_addr()?;
        relay.udp(
            robots_in,
            robots_out,
            SocketAddr::V4(vision),
            Duration::ZERO,
        )?;
        let field_in = relay.make_in(&hosts.field, move || listen(vision, Ipv4Addr::LOCALHOST))?;
        let field_out = relay.make_in(&hosts.field, || UdpSocket::bind("0.0.0.0:0"))?;
        relay.udp(field_in, field_out, crossing, delay)?;
        // The motors: the link at the field's address (delayed) -> the world's port.
        let commands = ports.commands;
        let commands_in = relay.make_in(&hosts.field, move || {
            UdpSocket::bind(SocketAddrV4::new(FIELD_ADDR, commands))
        })?;
        let commands_out = relay.make_in(&hosts.field, || UdpSocket::bind("127.0.0.1:0"))?;
        let world = SocketAddr::from((Ipv4Addr::LOCALHOST, ports.commands));
        relay.udp(commands_in, commands_out, world, delay)?;
        Ok(relay)
    }

    /// A socket made by a thread in namespace `ns`.
    fn make_in<T: Send + 'static>(
        &self,
        ns: &str,
        make: impl FnOnce() -> io::Result<T> + Send + 'static,
    ) -> io::Result<T> {
        let ns = ns.to_owned();
        std::thread::spawn(move || {
            enter(&ns)?;
            make()
        })
        .join()
        .map_err(|_| io::Error::other("a relay thread panicked"))?
    }

    fn spawn(&self, body: impl FnOnce() + Send + 'static) {
        let handle = std::thread::spawn(body);
        self.threads
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
            .push(handle);
    }

    /// Datagrams from `from` to `to` through `out`, each held for `delay`.
    fn udp(
        &self,
        from: UdpSocket,
        out: UdpSocket,
        to: SocketAddr,
        delay: Duration,
    ) -> io::Result<()> {
        from.set_read_timeout(Some(POLL))?;
        let (tx, rx) = mpsc::channel::<Due>();
        let stop = Arc::clone(&self.stop);
        self.spawn(move || {
            let mut buffer = vec![0; 65_536];
            while !stop.load(Ordering::Relaxed) {
                if let Ok(n) = from.recv(&mut buffer)
                    && tx
                        .send((Instant::now() + delay, buffer[..n].to_vec()))
                        .is_err()
                {
                    return;
                }
            }
        });
        self.spawn(move || {
            for (due, bytes) in rx {
                std::thread::sleep(due.saturating_duration_since(Instant::now()));
                let _ = out.send_to(&bytes, to);
            }
        });
        Ok(())
    }

    /// Accepts connections at the field's address on `port` and joins each, delayed both
    /// ways, to the field's loopback on the same port.
    fn tcp(&self, field: &str, port: u16, delay: Duration) -> io::Result<()> {
        let field = field.to_owned();
        let listener = self.make_in(&field, move || {
            let listener = TcpListener::bind(SocketAddrV4::new(FIELD_ADDR, port))?;
            listener.set_nonblocking(true)?;
            Ok(listener)
        })?;
        let stop = Arc::clone(&self.stop);
        let threads = Arc::clone(&self.threads);
        self.spawn(move || {
            // Connections made from here are the field's.
            if enter(&field).is_err() {
                return;
            }
            while !stop.load(Ordering::Relaxed) {
                let Ok((robots_side, _)) = listener.accept() else {
                    std::thread::sleep(Duration::from_millis(5));
                    continue;
                };
                let Ok(field_side) = TcpStream::connect((Ipv4Addr::LOCALHOST, port)) else {
                    continue;
                };
                for (a, b) in [
                    (robots_side.try_clone(), field_side.try_clone()),
                    (field_side.try_clone(), robots_side.try_clone()),
                ] {
                    if let (Ok(a), Ok(b)) = (a, b) {
                        let [reader, writer] = pipe(a, b, delay, &stop);
                        let mut list = threads
                            .lock()
                            .unwrap_or_else(std::sync::PoisonError::into_inner);
                        list.push(reader);
                        list.push(writer);
                    }
                }
            }
        });
        Ok(())
    }
}

/// Bytes read from `from` written to `to` `delay` later; `to` shut for writing at the end.
fn pipe(
    from: TcpStream,
    mut to: TcpStream,
    delay: Duration,
    stop: &Arc<AtomicBool>,
) -> [JoinHandle<()>; 2] {
    let (tx, rx) = mpsc::channel::<Due>();
    let stop = Arc::clone(stop);
    let mut from = from;
    let _ = from.set_nonblocking(false);
    let _ = from.set_read_timeout(Some(POLL));
    let _ = from.set_nodelay(true);
    let _ = to.set_nodelay(true);
    let reader = std::thread::spawn(move || {
        let mut buffer = vec![0; 65_536];
        while !stop.load(Ordering::Relaxed) {
            match from.read(&mut buffer) {
                Ok(0) => return,
                Ok(n) => {
                    if tx
                        .send((Instant::now() + delay, buffer[..n].to_vec()))
                        .is_err()
                    {
                        return;
                    }
                }
                Err(e)
                    if matches!(
                        e.kind(),
                        io::ErrorKind::WouldBlock | io::ErrorKind::TimedOut
                    ) => {}
                Err(_) => return,
            }
        }
    });
    let writer = std::thread::spawn(move || {
        for (due, bytes) in rx {
            std::thread::sleep(due.saturating_duration_since(Instant::now()));
            if to.write_all(&bytes).is_err() {
                break;
            }
        }
        let _ = to.shutdown(Shutdown::Both);
    });
    [reader, writer]
}

impl Drop for Relay {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        // A thread may add others while the list is drained: take until it stays empty.
        loop {
            let threads = std::mem::take(
                &mut *self
                    .threads
                    .lock()
                    .unwrap_or_else(std::sync::PoisonError::into_inner),
            );
            if threads.is_empty() {
                break;
            }
            for thread in threads {
                let _ = thread.join();
            }
        }
    }
}
