//! The rapier2d side of the world: the body and collider sets with their solver state,
//! the field's walls, the ball and the robot boxes with their materials, and the forces our
//! own model adds each substep (tyre traction, rolling resistance).

use hymas_geom::{Pose, norm};
use rapier2d::prelude::{
    BroadPhaseBvh, CCDSolver, CoefficientCombineRule, ColliderBuilder, ColliderHandle, ColliderSet,
    ImpulseJointSet, IntegrationParameters, IslandManager, MultibodyJointSet, NarrowPhase,
    PhysicsPipeline, RigidBodyBuilder, RigidBodyHandle, RigidBodySet, SoftBodySet, Vector,
};

use crate::config::{RobotType, SimConfig};
use crate::field::{FieldGeometry, WallShape};
use crate::robot::WheelCommand;

/// Rapier's length unit: our bodies are centimetres across, so its default tolerances,
/// tuned for metre-sized bodies, would allow 5 mm of penetration. A tenth of a metre makes
/// that 0.5 mm.
const LENGTH_UNIT: f32 = 0.1;

/// A contact counts as a touch when the surfaces are this close (m): rapier reports
/// contacts a little before the shapes meet.
const TOUCH_DISTANCE: f32 = 5e-4;

/// Rapier's sets and solver state: everything a step changes, so cloning it saves the
/// physics exactly.
#[derive(Clone)]
pub(crate) struct Physics {
    parameters: IntegrationParameters,
    islands: IslandManager,
    broad_phase: BroadPhaseBvh,
    narrow_phase: NarrowPhase,
    pub(crate) bodies: RigidBodySet,
    colliders: ColliderSet,
    impulse_joints: ImpulseJointSet,
    multibody_joints: MultibodyJointSet,
    soft_bodies: SoftBodySet,
    ccd_solver: CCDSolver,
}

/// The ball's body and collider.
#[derive(Clone, Copy)]
pub(crate) struct BallBody {
    pub(crate) body: RigidBodyHandle,
    pub(crate) collider: ColliderHandle,
}

impl Physics {
    /// Empty sets stepping at the configured physics rate.
    pub(crate) fn new(config: &SimConfig) -> Self {
        let mut parameters = IntegrationParameters {
            dt: config.physics_dt() as f32,
            length_unit: LENGTH_UNIT,
            ..IntegrationParameters::default()
        };
        parameters.num_solver_iterations = config.physics.solver_iterations;
        Self {
            parameters,
            islands: IslandManager::new(),
            broad_phase: BroadPhaseBvh::new(),
            narrow_phase: NarrowPhase::new(),
            bodies: RigidBodySet::new(),
            colliders: ColliderSet::new(),
            impulse_joints: ImpulseJointSet::new(),
            multibody_joints: MultibodyJointSet::new(),
            soft_bodies: SoftBodySet::new(),
            ccd_solver: CCDSolver::new(),
        }
    }

    /// One physics substep, with no gravity (the world is seen from above).
    pub(crate) fn step(&mut self, pipeline: &mut PhysicsPipeline) {
        pipeline.step(
            Vector::ZERO,
            &self.parameters,
            &mut self.islands,
            &mut self.broad_phase,
            &mut self.narrow_phase,
            &mut self.bodies,
            &mut self.colliders,
            &mut self.impulse_joints,
            &mut self.multibody_joints,
            &mut self.soft_bodies,
            &mut self.ccd_solver,
            &(),
            &(),
        );
    }

    /// Whether the ball touches the robot with collider `robot` after the last step.
    pub(crate) fn touches(&self, ball: ColliderHandle, robot: ColliderHandle) -> bool {
        // A contact the solver pushed on is a touch even if the bounce it made happened
        // before the shapes met (rapier's speculative contacts).
        self.narrow_phase
            .contact_pair(ball, robot)
            .is_some_and(|pair| {
                pair.total_impulse_magnitude() > 0.0
                    || pair
                        .find_deepest_contact()
                        .is_some_and(|(_, contact)| contact.dist <= TOUCH_DISTANCE)
            })
    }

    /// A fixed body as a parent to `colliders`: the walls.
    pub(crate) fn add_fixed(&mut self, colliders: impl IntoIterator<Item = ColliderBuilder>) {
        let body = self.bodies.insert(RigidBodyBuilder::fixed());
        for collider in colliders {
            self.colliders
                .insert_with_parent(collider, body, &mut self.bodies);
        }
    }

    // Restitution and friction per pair come from the combine rules: the ball takes the
    // larger value (its own is zero, so ball-wall uses the wall's and ball-robot the
    // robot's), robots multiply (robot-wall and robot-robot contacts are nearly dead).
    pub(crate) fn add_walls(&mut self, field: &FieldGeometry, config: &SimConfig) {
        self.add_fixed(field.walls().into_iter().map(|wall| {
            wall_collider(wall)
                .restitution(config.ball.wall_restitution as f32)
                .restitution_combine_rule(CoefficientCombineRule::Multiply)
                .friction(config.ball.friction as f32)
                .friction_combine_rule(CoefficientCombineRule::Multiply)
        }));
    }

    /// A dynamic body that never sleeps, carrying `collider`.
    pub(crate) fn add_body(
        &mut self,
        body: RigidBodyBuilder,
        collider: ColliderBuilder,
    ) -> (RigidBodyHandle, ColliderHandle) {
        let body = self.bodies.insert(body.can_sleep(false));
        let collider = self
            .colliders
            .insert_with_parent(collider, body, &mut self.bodies);
        (body, collider)
    }

    pub(crate) fn add_ball(&mut self, config: &SimConfig) -> BallBody {
        let collider = ball_collider(config)
            .restitution(0.0)
            .restitution_combine_rule(CoefficientCombineRule::Max)
            .friction(0.0)
            .friction_combine_rule(CoefficientCombineRule::Max);
        let (body, collider) = self.add_body(ball_body(), collider);
        BallBody { body, collider }
    }

    pub(crate) fn add_robot(
        &mut self,
        spec: &RobotType,
        pose: Pose,
        config: &SimConfig,
    ) -> (RigidBodyHandle, ColliderHandle) {
        let (restitution, friction) = ball_contact(spec, config);
        let collider = robot_collider(spec)
            .restitution(restitution as f32)
            .restitution_combine_rule(CoefficientCombineRule::Multiply)
            .friction(friction as f32)
            .friction_combine_rule(CoefficientCombineRule::Multiply);
        self.add_body(robot_body(pose), collider)
    }
}

/// A robot's restitution and friction against the ball, from its ball control `c`: the
/// ball bounces off it with `robot_restitution x (1 - c) / 0.5` and grips it with
/// `friction x c / 0.5`, so the standard robot (c = 0.5) has the ball's configured values,
/// a good handler keeps the ball at its front and a poor one knocks it away.
pub fn ball_contact(spec: &RobotType, config: &SimConfig) -> (f64, f64) {
    let c = spec.ball_control;
    (
        (config.ball.robot_restitution * (1.0 - c) * 2.0).clamp(0.0, 1.0),
        config.ball.friction * c * 2.0,
    )
}

/// The collider of one piece of the field's boundary, before its material is set.
pub(crate) fn wall_collider(wall: WallShape) -> ColliderBuilder {
    match wall {
        WallShape::Box {
            center,
            half_extents,
        } => ColliderBuilder::cuboid(half_extents[0] as f32, half_extents[1] as f32)
            .translation(to_vector(center)),
        WallShape::Triangle { corners: [a, b, c] } => {
            ColliderBuilder::triangle(to_vector(a), to_vector(b), to_vector(c))
        }
    }
}

/// The ball's body: it rolls, it does not spin, and continuous collision detection keeps a
/// fast ball from passing through a wall.
pub(crate) fn ball_body() -> RigidBodyBuilder {
    RigidBodyBuilder::dynamic()
        .lock_rotations()
        .ccd_enabled(true)
}

/// The ball's collider, before its material is set.
pub(crate) fn ball_collider(config: &SimConfig) -> ColliderBuilder {
    ColliderBuilder::ball(config.ball.radius as f32).mass(config.ball.mass as f32)
}

/// A robot's body standing at `pose`.
pub(crate) fn robot_body(pose: Pose) -> RigidBodyBuilder {
    RigidBodyBuilder::dynamic()
        .translation(to_vector(pose.position()))
        .rotation(pose.theta as f32)
}

/// A robot's box, before its material is set.
pub(crate) fn robot_collider(spec: &RobotType) -> ColliderBuilder {
    let half = spec.size as f32 / 2.0;
    ColliderBuilder::cuboid(half, half).mass(spec.mass as f32)
}

/// The tyres: each wheel's friction impulse drives the body toward the motion its wheels'
/// speeds dictate (no sideways slip, forward and turning speed from the two rims), bounded
/// by Coulomb friction, so a robot grips the floor yet can be shoved by a stronger push.
pub(crate) fn apply_traction(
    bodies: &mut RigidBodySet,
    handle: RigidBodyHandle,
    spec: &RobotType,
    wheels: WheelCommand,
    gravity: f64,
    dt: f64,
) {
    let body = &mut bodies[handle];
    let theta = f64::from(body.rotation().angle());
    let (sin, cos) = theta.sin_cos();
    let [vx, vy] = to_array(body.linvel());
    let omega = f64::from(body.angvel());
    let (mass, track) = (spec.mass, spec.track_width);
    let inertia = mass * spec.size * spec.size / 6.0;
    let forward = vx * cos + vy * sin;
    let sideways = -vx * sin + vy * cos;
    // Impulses that would cancel every slip within this substep.
    let push = mass * ((wheels.left + wheels.right) / 2.0 - forward);
    let twist = 2.0 * inertia * ((wheels.right - wheels.left) / track - omega) / track;
    let lateral = -mass * sideways / 2.0;
    let limit = spec.traction * mass * gravity / 2.0 * dt;
    let clamp = |longitudinal: f64| {
        let magnitude = norm([longitudinal, lateral]);
        let scale = if magnitude > limit {
            limit / magnitude
        } else {
            1.0
        };
        (longitudinal * scale, lateral * scale)
    };
    let (left, left_lateral) = clamp((push - twist) / 2.0);
    let (right, right_lateral) = clamp((push + twist) / 2.0);
    let along = left + right;
    let across = left_lateral + right_lateral;
    let impulse = [along * cos - across * sin, along * sin + across * cos];
    body.apply_impulse(to_vector(impulse), true);
    body.apply_torque_impulse(((right - left) * track / 2.0) as f32, true);
}

/// Rolling resistance: the ball loses speed at a constant rate until it stops.
pub(crate) fn roll_ball(bodies: &mut RigidBodySet, ball: BallBody, deceleration: f64, dt: f64) {
    let body = &mut bodies[ball.body];
    let velocity = body.linvel();
    let speed = f64::from(velocity.length());
    if speed > 0.0 {
        let slower = (speed - deceleration * dt).max(0.0);
        body.set_linvel(velocity * (slower / speed) as f32, true);
    }
}

pub(crate) fn to_vector([x, y]: [f64; 2]) -> Vector {
    Vector::new(x as f32, y as f32)
}

pub(crate) fn to_array(v: Vector) -> [f64; 2] {
    [f64::from(v.x), f64::from(v.y)]
}
