//! The world as a team process sees it: the simulator's camera (FIRASim `Environment`
//! frames on the vision group), filtered into the process's own world model and game view,
//! and the robots' motors (a FIRASim `Packet` with one robot's wheel speeds in rad/s).
//! Every process of a team keeps a world model of its own from the camera, as every
//! robot's host in the league gets the camera's multicast: no process relays the view, so
//! none is a single point of failure, and a frame reaches each agent without another hop.

use std::io;
use std::net::{Ipv4Addr, SocketAddr, SocketAddrV4, UdpSocket};

use hymas_agents::{Percept, RobotId, WheelSpeeds};
use hymas_league::fira::{Command, Commands, Packet};
use hymas_league::{decode_environment, encode, listen, sender, vision_frame};
use hymas_sim::{Team, WheelCommand};
use hymas_team::master::team_percepts;
use hymas_team::matches::FrameFeed;

/// Where a team process's camera and motors are.
#[derive(Debug, Clone)]
pub struct CameraEndpoints {
    /// Vision in: FIRASim's 224.0.0.1:10002.
    pub vision: SocketAddrV4,
    /// Wheel commands out: the simulator's command port.
    pub commands: SocketAddr,
    /// The interface multicast is joined on.
    pub interface: Ipv4Addr,
    /// Wheel radius (m) turning rim speeds into rad/s.
    pub wheel_radius: f64,
}

/// The camera and motors of one process, as the real-time runtime's world.
pub struct Camera {
    feed: FrameFeed,
    vision: UdpSocket,
    out: UdpSocket,
    endpoints: CameraEndpoints,
    buffer: Vec<u8>,
    last_step: Option<u32>,
    frames: u64,
    percepts: Vec<(u8, Percept)>,
    /// Datagrams on the vision port that were not a frame.
    pub undecodable: u64,
}

impl Camera {
    /// Listens for frames for `feed`'s team.
    ///
    /// # Errors
    ///
    /// A socket that cannot be opened, with the address in the message.
    pub fn open(feed: FrameFeed, endpoints: CameraEndpoints) -> io::Result<Self> {
        let vision = listen(endpoints.vision, endpoints.interface).map_err(|e| {
            io::Error::new(
                e.kind(),
                format!("cannot listen for vision on {}: {e}", endpoints.vision),
            )
        })?;
        vision.set_nonblocking(true)?;
        Ok(Self {
            feed,
            vision,
            out: sender(endpoints.interface)?,
            endpoints,
            buffer: vec![0; 65_536],
            last_step: None,
            frames: 0,
            percepts: Vec::new(),
            undecodable: 0,
        })
    }

    /// Frames taken in so far.
    pub fn frames(&self) -> u64 {
        self.frames
    }

    /// Takes in every frame waiting (the newest wins); true if one was new.
    fn take_frames(&mut self) -> bool {
        let mut newest = None;
        while let Ok(n) = self.vision.recv(&mut self.buffer) {
            match decode_environment(&self.buffer[..n]) {
                Ok(env) if self.last_step.is_none_or(|s| env.step > s) => {
                    self.last_step = Some(env.step);
                    newest = Some(env);
                }
                Ok(_) => {}
                Err(_) => self.undecodable += 1,
            }
        }
        let Some(env) = newest else {
            return false;
        };
        self.frames += 1;
        let time = f64::from(env.step) / 1000.0;
        let score = match self.feed.colour() {
            Team::Blue => (env.goals_blue, env.goals_yellow),
            Team::Yellow => (env.goals_yellow, env.goals_blue),
        };
        self.feed
            .update(time, &vision_frame(&env, self.frames), score);
        self.percepts = team_percepts(self.feed.model(), self.feed.colour());
        true
    }
}

impl hymas_agents::World for Camera {
    fn sense(&mut self, robot: RobotId, percept: &mut Percept) -> bool {
        let found = self.percepts.iter().find(|(k, _)| u32::from(*k) == robot.0);
        match found {
            Some((_, p)) => {
                percept.clone_from(p);
                true
            }
            None => false,
        }
    }

    fn actuate(&mut self, robot: RobotId, wheels: WheelSpeeds) {
        let Ok(number) = u8::try_from(robot.0) else {
            return;
        };
        self.feed
            .commanded(number, WheelCommand::new(wheels.left, wheels.right));
        let scale = 1.0 / self.endpoints.wheel_radius;
        let packet = Packet {
            cmd: Some(Commands {
                robot_commands: vec![Command {
                    id: robot.0,
                    yellowteam: self.feed.colour() == Team::Yellow,
                    wheel_left: wheels.left * scale,
                    wheel_right: wheels.right * scale,
                }],
            }),
            replace: None,
        };
        if let Ok(bytes) = encode(&packet) {
            // UDP may lose it; the next cycle sends another.
            let _ = self.out.send_to(&bytes, self.endpoints.commands);
        }
    }

    fn step(&mut self, _dt: f64) {
        self.take_frames();
    }
}
