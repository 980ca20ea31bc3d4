#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| hymas_fuzz_harness::replay_jsonl(data));
