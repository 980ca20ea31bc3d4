//! The league's datagrams (`crates/league`): FIRASim's and VSSReferee's messages off UDP.

use hymas_league::{
    Datagram, MAX_DATAGRAM, WireError, decode_command, decode_environment, decode_packet,
    decode_placement, encode,
};

/// One UDP datagram through every decoder of `hymas_league` (a `Packet`, an `Environment`,
/// a `VSSRef_Command`, a `VSSRef_Placement`). A datagram over `MAX_DATAGRAM` bytes is
/// refused unread. What a decoder accepts has finite numbers only, encodes again (or is
/// refused as oversized: prost writes a negative enum value in ten bytes, which the input
/// may have held in five) and decodes back to the same message.
pub fn league_datagram(data: &[u8]) {
    if data.len() > MAX_DATAGRAM {
        let refused = matches!(decode_packet(data), Err(WireError::Oversized { .. }));
        assert!(refused, "an oversized datagram was read");
    }
    if let Ok(msg) = decode_packet(data) {
        round_trip(&msg);
    }
    if let Ok(msg) = decode_environment(data) {
        round_trip(&msg);
    }
    if let Ok(msg) = decode_command(data) {
        round_trip(&msg);
    }
    if let Ok(msg) = decode_placement(data) {
        round_trip(&msg);
    }
}

fn round_trip<M: Datagram>(msg: &M) {
    assert!(
        msg.non_finite().is_none(),
        "a non-finite number was accepted"
    );
    match encode(msg) {
        Ok(bytes) => {
            let again = hymas_league::decode::<M>(&bytes)
                .unwrap_or_else(|e| panic!("the re-encoded {} is refused: {e}", M::KIND));
            assert_eq!(&again, msg, "{} changed on the way back", M::KIND);
        }
        Err(WireError::Oversized { len, .. }) => assert!(len > MAX_DATAGRAM),
        Err(e) => panic!("an accepted {} does not encode: {e}", M::KIND),
    }
}
