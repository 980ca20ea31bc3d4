#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| hymas_fuzz_harness::league_datagram(data));
