//! Fuzz the bulk-data reader: any bytes, as a deck, through `Deck::parse` and
//! `Deck::into_model` (normal and strict). It must never panic; an error must be located
//! (name the file).
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::path::Path;
use wingdiv_core::bulk::{Deck, ReadOptions};
use wingdiv_elements as _;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    // A path in a directory with nothing to include: INCLUDE lines fail cleanly.
    let path = Path::new("/nonexistent-wingdiv-fuzz/fuzz.bdf");
    match Deck::parse(text, path) {
        Err(e) => assert!(e.to_string().contains("fuzz.bdf"), "unlocated read error: {e}"),
        Ok(deck) => {
            for strict in [false, true] {
                if let Err(e) = deck.clone().into_model(ReadOptions { strict }) {
                    let _ = e.class();
                    let m = e.to_string();
                    assert!(!m.is_empty());
                }
            }
        }
    }
});
