//! What is wrong with bytes that do not decode: a walk over the CBOR
//! headers (RFC 8949, section 3) that builds no value, for the plain-word
//! messages of [`super::store`]'s decoder. It allocates only its stack of
//! open containers, at most [`MAX_DEPTH`] deep, and reads each byte once.

/// Deeper nesting than any record or checkpoint has (ciborium refuses more
/// than 256 levels).
pub(crate) const MAX_DEPTH: usize = 256;

/// A length no file of ours comes near (4 GiB): a claim past the end of
/// the bytes above it is a damaged or crafted length field; one below it
/// is a write cut short (the bytes there are a valid beginning).
pub(crate) const ABSURD: u64 = 1 << 32;

/// The shape of a byte string read as one CBOR item.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) enum Shape {
    /// No byte at all.
    Empty,
    /// One whole item (perhaps with more bytes after it).
    Whole,
    /// The bytes end inside an item: a write cut short.
    Truncated,
    /// A length field that claims more than the rest of the bytes could
    /// hold (each byte string byte, array item or map entry takes at least
    /// one byte), and more than [`ABSURD`]: no cut-short write explains it.
    /// A smaller claim past the end is [`Shape::Truncated`].
    Length {
        /// Where the item with the length starts.
        offset: usize,
        /// The length it claims.
        claimed: u64,
        /// What it counts (bytes, items, entries).
        unit: &'static str,
        /// The bytes after its header.
        left: usize,
    },
    /// A byte that cannot start a CBOR item there.
    Invalid {
        /// Its offset.
        offset: usize,
        /// The byte.
        byte: u8,
    },
    /// Nested more than [`MAX_DEPTH`] containers deep.
    TooDeep {
        /// Where the container too many starts.
        offset: usize,
    },
}

/// An open container.
enum Open {
    /// Items still to come.
    Items(u64),
    /// Items until a break byte (`0xff`).
    UntilBreak,
}

/// The shape of `bytes`.
pub(crate) fn shape(bytes: &[u8]) -> Shape {
    if bytes.is_empty() {
        return Shape::Empty;
    }
    let mut open = vec![Open::Items(1)];
    let mut pos = 0usize;
    loop {
        match open.last() {
            None => return Shape::Whole,
            Some(Open::Items(0)) => {
                open.pop();
                continue;
            }
            Some(_) => {}
        }
        let Some(&byte) = bytes.get(pos) else {
            return Shape::Truncated;
        };
        let start = pos;
        pos += 1;
        if byte == 0xff {
            // A break closes an indefinite container, nothing else.
            if matches!(open.last(), Some(Open::UntilBreak)) {
                open.pop();
                continue;
            }
            return Shape::Invalid {
                offset: start,
                byte,
            };
        }
        let (major, info) = (byte >> 5, byte & 0x1f);
        let arg = match info {
            0..=23 => Some(u64::from(info)),
            24..=27 => {
                let n = 1usize << (info - 24);
                let Some(b) = bytes.get(pos..pos + n) else {
                    return Shape::Truncated;
                };
                pos += n;
                Some(b.iter().fold(0u64, |a, &x| (a << 8) | u64::from(x)))
            }
            // 28-30 are reserved; 31 (indefinite) only for strings and
            // containers.
            31 if (2..=5).contains(&major) => None,
            _ => {
                return Shape::Invalid {
                    offset: start,
                    byte,
                }
            }
        };
        let left = bytes.len() - pos;
        // A tag is followed by the item it tags, which takes the slot.
        if major == 6 {
            continue;
        }
        if let Some(Open::Items(n)) = open.last_mut() {
            *n -= 1;
        }
        match (major, arg) {
            (2 | 3, Some(n)) => {
                if n > left as u64 && n <= ABSURD {
                    return Shape::Truncated;
                }
                if n > left as u64 {
                    return Shape::Length {
                        offset: start,
                        claimed: n,
                        unit: "bytes",
                        left,
                    };
                }
                pos += n as usize;
            }
            (4 | 5, Some(n)) => {
                let (items, unit) = if major == 4 {
                    (Some(n), "items")
                } else {
                    (n.checked_mul(2), "entries")
                };
                match items {
                    // Past the end but not absurd: the walk goes on and
                    // finds where the bytes stop (a write cut short).
                    Some(items) if items <= left as u64 || items <= ABSURD => {
                        if open.len() > MAX_DEPTH {
                            return Shape::TooDeep { offset: start };
                        }
                        open.push(Open::Items(items));
                    }
                    _ => {
                        return Shape::Length {
                            offset: start,
                            claimed: n,
                            unit,
                            left,
                        }
                    }
                }
            }
            (2..=5, None) => {
                if open.len() > MAX_DEPTH {
                    return Shape::TooDeep { offset: start };
                }
                open.push(Open::UntilBreak);
            }
            _ => {} // integers, floats, simple values: whole already
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shapes() {
        assert_eq!(shape(&[]), Shape::Empty);
        assert_eq!(shape(&[0x01]), Shape::Whole);
        // [1, "ab"] and trailing bytes.
        assert_eq!(shape(&[0x82, 0x01, 0x62, b'a', b'b', 0x00]), Shape::Whole);
        // A string cut short, and one whose length no file reaches.
        assert_eq!(shape(&[0x82, 0x01, 0x62, b'a']), Shape::Truncated);
        let mut huge = vec![0x5b, 0, 0, 0, 1, 0, 0, 0, 1];
        huge.push(b'a');
        assert_eq!(
            shape(&huge),
            Shape::Length {
                offset: 0,
                claimed: (1 << 32) + 1,
                unit: "bytes",
                left: 1
            }
        );
        assert_eq!(shape(&[0x83, 0x01, 0x02]), Shape::Truncated);
        assert_eq!(shape(&[0x19, 0x01]), Shape::Truncated);
        // An array of 2^64 - 1 items.
        let mut crafted = vec![0x9b];
        crafted.extend([0xff; 8]);
        crafted.push(0x00);
        assert!(matches!(
            shape(&crafted),
            Shape::Length {
                offset: 0,
                claimed: u64::MAX,
                unit: "items",
                left: 1
            }
        ));
        // A map of 2^63 entries: 2^64 items, more than any file.
        let mut map = vec![0xbb, 0x80];
        map.extend([0; 7]);
        assert!(matches!(
            shape(&map),
            Shape::Length {
                unit: "entries",
                ..
            }
        ));
        assert_eq!(
            shape(&[0x1c]),
            Shape::Invalid {
                offset: 0,
                byte: 0x1c
            }
        );
        assert_eq!(
            shape(&[0x81, 0xff]),
            Shape::Invalid {
                offset: 1,
                byte: 0xff
            }
        );
        // Indefinite array [_ 1, 2] and a tagged integer.
        assert_eq!(shape(&[0x9f, 0x01, 0x02, 0xff]), Shape::Whole);
        assert_eq!(shape(&[0xc1, 0x1a, 0, 0, 0, 1]), Shape::Whole);
        // 256 levels are accepted (offsets 0..=255); the 257th is refused.
        assert_eq!(shape(&[0x9f; 1000]), Shape::TooDeep { offset: 256 });
    }
}
