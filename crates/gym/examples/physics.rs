//! The physics measures docs/python.md sets against rSoccer's (rc-robosim): a rolling
//! ball, a robot's start at full speed, a spin, a robot driving into a still ball, each on
//! VSS-v0's world (25 ms steps), printed as JSON. `benches/python/physics.sh` runs this and
//! rSoccer's counterpart and prints the table.

use hymas_gym::vss_config;
use hymas_sim::{League, Lineup, PlayerId, Pose, Team, WheelCommand, World};

/// rSoccer's top wheel speed at the rim (m/s).
const MAX_V: f64 = hymas_gym::RSOCCER_MAX_V;
const DT: f64 = hymas_gym::STEP_SECONDS;

/// A world with the ball at `ball` (moving at `velocity`), blue 0 at `robot`, and the five
/// others parked by the walls, out of the way.
fn world(ball: [f64; 2], velocity: [f64; 2], robot: Pose) -> World {
    let mut world = World::new(&vss_config(), League::Small, &Lineup::uniform(3), 1).unwrap();
    world.place_ball(ball, velocity).unwrap();
    world
        .place_robot(PlayerId::new(Team::Blue, 0), robot)
        .unwrap();
    let parked = [
        (-0.55, 0.55),
        (0.0, 0.55),
        (0.55, 0.55),
        (-0.55, -0.55),
        (0.55, -0.55),
    ];
    let others = [
        PlayerId::new(Team::Blue, 1),
        PlayerId::new(Team::Blue, 2),
        PlayerId::new(Team::Yellow, 0),
        PlayerId::new(Team::Yellow, 1),
        PlayerId::new(Team::Yellow, 2),
    ];
    for (id, (x, y)) in others.into_iter().zip(parked) {
        world.place_robot(id, Pose::new(x, y, 0.0)).unwrap();
    }
    world
}

/// Steps `world` for `seconds` with blue 0's wheels at `wheels` (m/s), calling `each`
/// after every step with the time.
fn run(world: &mut World, seconds: f64, wheels: [f64; 2], mut each: impl FnMut(f64, &World)) {
    let steps = (seconds / DT).round() as usize;
    let command = WheelCommand::new(wheels[0], wheels[1]);
    for k in 1..=steps {
        world
            .step(&[(PlayerId::new(Team::Blue, 0), command)])
            .unwrap();
        each(k as f64 * DT, world);
    }
}

fn speed(v: [f64; 2]) -> f64 {
    v[0].hypot(v[1])
}

fn main() {
    // A ball rolled at 1 m/s.
    let mut w = world([-0.5, 0.3], [1.0, 0.0], Pose::new(0.6, -0.3, 0.0));
    let mut ball = Record::default();
    let mut stopped = None;
    run(&mut w, 5.0, [0.0, 0.0], |t, w| {
        let state = w.state();
        let v = speed(state.ball.velocity);
        if (t - 0.5).abs() < 1e-9 {
            ball.put("ball speed after 0.5 s (m/s)", v);
        }
        if (t - 1.0).abs() < 1e-9 {
            ball.put("ball speed after 1 s (m/s)", v);
            ball.put("ball travel in 1 s (m)", state.ball.position[0] + 0.5);
        }
        if t >= 0.2 && v < 0.01 && stopped.is_none() {
            stopped = Some((t, state.ball.position[0] + 0.5));
        }
    });
    let (t, d) = stopped.unwrap_or((f64::NAN, f64::NAN));
    ball.put("ball stops after (s)", t);
    ball.put("ball stops after (m)", d);
    // A robot from rest, both wheels at rSoccer's top speed.
    let mut w = world([0.6, 0.3], [0.0, 0.0], Pose::new(-0.5, -0.2, 0.0));
    run(&mut w, 1.0, [MAX_V, MAX_V], |t, w| {
        let state = w.state();
        let robot = state.robot(PlayerId::new(Team::Blue, 0)).unwrap();
        for (at, name) in [
            (0.1, "robot speed after 0.1 s (m/s)"),
            (0.25, "robot speed after 0.25 s (m/s)"),
            (1.0, "robot speed after 1 s (m/s)"),
        ] {
            if (t - at).abs() < 1e-9 {
                ball.put(name, speed(robot.velocity));
            }
        }
        if (t - 1.0).abs() < 1e-9 {
            ball.put("robot travel in 1 s (m)", robot.pose.x + 0.5);
        }
    });
    // A spin: wheels at minus and plus the top speed.
    let mut w = world([0.6, 0.3], [0.0, 0.0], Pose::new(0.0, 0.0, 0.0));
    run(&mut w, 0.5, [-MAX_V, MAX_V], |t, w| {
        let state = w.state();
        let robot = state.robot(PlayerId::new(Team::Blue, 0)).unwrap();
        if (t - 0.5).abs() < 1e-9 {
            ball.put(
                "turn rate after 0.5 s (deg/s)",
                robot.angular_velocity.to_degrees(),
            );
        }
    });
    // A robot driving at full speed into a still ball 0.3 m ahead.
    let mut w = world([0.0, 0.0], [0.0, 0.0], Pose::new(-0.3, 0.0, 0.0));
    let mut fastest: f64 = 0.0;
    run(&mut w, 1.0, [MAX_V, MAX_V], |_, w| {
        fastest = fastest.max(speed(w.state().ball.velocity));
    });
    ball.put("ball's top speed when driven into (m/s)", fastest);
    println!("{}", serde_json::Value::Object(ball.0));
}

/// The measures by name.
#[derive(Default)]
struct Record(serde_json::Map<String, serde_json::Value>);

impl Record {
    fn put(&mut self, key: &str, value: f64) {
        self.0.insert(key.to_owned(), serde_json::json!(value));
    }
}
