//! Property tests: every wire message (and the envelope carrying it) decodes to what was
//! encoded, floats bit for bit, and a rule book written as TOML reads back equal. Cycle
//! trace records are only ever written (`CycleRecord::to_json`), so they have no pair to test.

use hymas_agents::{
    Action, ActuatorToReasoning, AgentId, AgentKind, Claim, Condition, Envelope, Intention,
    MasterToReasoning, Message, MotionCommand, Op, Point, Pose, ReasoningToActuator,
    ReasoningToMaster, ReasoningToReasoning, Recipient, RobotId, Rule, RuleBook, WheelSpeeds, Wire,
};
use proptest::prelude::*;

fn finite() -> impl Strategy<Value = f64> {
    any::<f64>().prop_filter("finite", |v| v.is_finite())
}

fn text() -> impl Strategy<Value = String> {
    "\\PC{0,12}"
}

fn pose() -> impl Strategy<Value = Pose> {
    (finite(), finite(), finite()).prop_map(|(x, y, theta)| Pose::new(x, y, theta))
}

fn point() -> impl Strategy<Value = Point> {
    (finite(), finite()).prop_map(|(x, y)| Point { x, y })
}

fn robot() -> impl Strategy<Value = RobotId> {
    any::<u32>().prop_map(RobotId)
}

fn claim() -> impl Strategy<Value = Claim> {
    (any::<i32>(), finite()).prop_map(|(priority, benefit)| Claim { priority, benefit })
}

fn master_to_reasoning() -> impl Strategy<Value = MasterToReasoning> {
    prop_oneof![
        (text(), prop::collection::vec((robot(), text()), 0..4))
            .prop_map(|(strategy, roles)| MasterToReasoning::Roles { strategy, roles }),
        prop::option::of(text()).prop_map(|role| MasterToReasoning::Admitted { role }),
        text().prop_map(|reason| MasterToReasoning::Refused { reason }),
    ]
}

fn reasoning_to_master() -> impl Strategy<Value = ReasoningToMaster> {
    let rows = prop::collection::vec(prop::collection::vec(finite(), 0..3), 0..3);
    prop_oneof![
        (pose(), finite(), prop::option::of(text()), any::<usize>()).prop_map(
            |(pose, health, role, stage)| ReasoningToMaster::Heartbeat {
                pose,
                health,
                role,
                stage
            }
        ),
        text().prop_map(|reason| ReasoningToMaster::Fault { reason }),
        (
            prop::collection::vec((text(), rows), 0..3),
            finite(),
            pose()
        )
            .prop_map(|(abilities, health, pose)| ReasoningToMaster::JoinRequest {
                abilities,
                health,
                pose
            }),
    ]
}

fn reasoning_to_reasoning() -> impl Strategy<Value = ReasoningToReasoning> {
    prop_oneof![
        (pose(), point(), point(), claim(), prop::option::of(robot())).prop_map(
            |(pose, velocity, goal, claim, yielding_to)| {
                ReasoningToReasoning::Intention(Intention {
                    pose,
                    velocity,
                    goal,
                    claim,
                    yielding_to,
                })
            }
        ),
        (any::<u64>(), claim())
            .prop_map(|(conflict, claim)| ReasoningToReasoning::Propose { conflict, claim }),
        (any::<u64>(), robot())
            .prop_map(|(conflict, yielder)| ReasoningToReasoning::Answer { conflict, yielder }),
    ]
}

fn motion() -> impl Strategy<Value = MotionCommand> {
    prop_oneof![
        (pose(), finite()).prop_map(|(pose, speed)| MotionCommand::Target { pose, speed }),
        (finite(), finite()).prop_map(|(v, omega)| MotionCommand::Velocity { v, omega }),
        Just(MotionCommand::Stop),
    ]
}

fn actuator_to_reasoning() -> impl Strategy<Value = ActuatorToReasoning> {
    (finite(), finite(), prop::option::of(text())).prop_map(|(left, right, reflex)| {
        ActuatorToReasoning::Status {
            wheels: WheelSpeeds { left, right },
            reflex,
        }
    })
}

fn message() -> impl Strategy<Value = Message> {
    prop_oneof![
        master_to_reasoning().prop_map(Message::MasterToReasoning),
        reasoning_to_master().prop_map(Message::ReasoningToMaster),
        reasoning_to_reasoning().prop_map(Message::ReasoningToReasoning),
        motion().prop_map(|m| Message::ReasoningToActuator(ReasoningToActuator::Command(m))),
        actuator_to_reasoning().prop_map(Message::ActuatorToReasoning),
    ]
}

fn agent() -> impl Strategy<Value = AgentId> {
    prop_oneof![
        Just(AgentId::Master),
        robot().prop_map(AgentId::Reasoning),
        robot().prop_map(AgentId::Actuator),
    ]
}

fn recipient() -> impl Strategy<Value = Recipient> {
    prop_oneof![
        agent().prop_map(Recipient::One),
        prop_oneof![
            Just(AgentKind::Master),
            Just(AgentKind::Reasoning),
            Just(AgentKind::Actuator)
        ]
        .prop_map(Recipient::Broadcast),
    ]
}

fn envelope() -> impl Strategy<Value = Envelope> {
    (
        agent(),
        recipient(),
        any::<u64>(),
        finite(),
        any::<u64>(),
        message(),
    )
        .prop_map(
            |(from, to, sent_cycle, sent_time, sequence, message)| Envelope {
                from,
                to,
                sent_cycle,
                sent_time,
                sequence,
                message,
            },
        )
}

/// Bit-for-bit equality of the floats too: `==` would let -0.0 pass for 0.0.
fn same_bits<T: std::fmt::Debug>(a: &T, b: &T) -> bool {
    format!("{a:?}") == format!("{b:?}")
}

proptest! {
    #[test]
    fn every_message_type_decodes_to_what_was_encoded(
        m2r in master_to_reasoning(),
        r2m in reasoning_to_master(),
        r2r in reasoning_to_reasoning(),
        command in motion(),
        a2r in actuator_to_reasoning(),
    ) {
        let back = MasterToReasoning::decode(&m2r.encode()).unwrap();
        prop_assert!(same_bits(&back, &m2r));
        let back = ReasoningToMaster::decode(&r2m.encode()).unwrap();
        prop_assert!(same_bits(&back, &r2m));
        let back = ReasoningToReasoning::decode(&r2r.encode()).unwrap();
        prop_assert!(same_bits(&back, &r2r));
        let r2a = ReasoningToActuator::Command(command);
        let back = ReasoningToActuator::decode(&r2a.encode()).unwrap();
        prop_assert!(same_bits(&back, &r2a));
        let back = ActuatorToReasoning::decode(&a2r.encode()).unwrap();
        prop_assert!(same_bits(&back, &a2r));
    }

    #[test]
    fn an_envelope_decodes_to_what_was_encoded(envelope in envelope()) {
        let back = Envelope::decode(&envelope.encode()).unwrap();
        prop_assert!(same_bits(&back, &envelope));
    }

    #[test]
    fn an_envelope_cut_short_is_a_decode_error(envelope in envelope(), cut in any::<prop::sample::Index>()) {
        let bytes = envelope.encode();
        let at = cut.index(bytes.len());
        prop_assert!(Envelope::decode(&bytes[..at]).is_err());
    }

    #[test]
    fn a_rule_book_reads_back_from_its_toml(
        interval in 0.0..1e6f64,
        names in prop::collection::btree_set("[a-z]{1,8}", 1..4),
        rules in prop::collection::vec(
            ("\\PC{0,10}", any::<i32>(), prop::collection::vec(("[a-z_]{1,10}", 0..6usize, -1e9..1e9f64), 0..3), any::<Option<prop::sample::Index>>()),
            0..4,
        ),
    ) {
        let names: Vec<String> = names.into_iter().collect();
        let tasks = ["keeper", "striker"];
        let ops = [Op::Less, Op::LessOrEqual, Op::Greater, Op::GreaterOrEqual, Op::Equal, Op::NotEqual];
        let book = RuleBook {
            min_strategy_interval: interval,
            initial_strategy: names[0].clone(),
            strategies: names.iter().map(|name| hymas_agents::Strategy {
                name: name.clone(),
                tasks: tasks.iter().map(|t| (*t).to_owned()).collect(),
            }).collect(),
            rules: rules.into_iter().map(|(name, priority, when, target)| Rule {
                name,
                priority,
                when: when.into_iter().map(|(fact, op, value)| Condition { fact, op: ops[op], value }).collect(),
                action: match target {
                    Some(k) => Action::Strategy(names[k.index(names.len())].clone()),
                    None => Action::Reassign,
                },
            }).collect(),
        };
        let text = toml::to_string(&book).unwrap();
        let back = RuleBook::from_toml(&text, &tasks).unwrap();
        prop_assert!(same_bits(&back, &book), "{}", text);
    }
}
