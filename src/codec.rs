//! The one little-endian codec of GearPair's byte formats: the serialized
//! FMU states ([`crate::fmi::state_bytes`]) and the study's tasks and
//! results (the crate gearpair-study's `frame`, `wire` and `sweep::wire`).
//! Integers are little-endian, every f64 travels as its bits (so a value
//! read back is bitwise the one written); each format adds its own header,
//! fields and errors on top.

/// Bytes being written.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LeWriter(pub Vec<u8>);

impl LeWriter {
    pub fn with_capacity(n: usize) -> LeWriter {
        LeWriter(Vec::with_capacity(n))
    }
    pub fn bytes(&mut self, b: &[u8]) {
        self.0.extend_from_slice(b);
    }
    pub fn u8(&mut self, x: u8) {
        self.0.push(x);
    }
    pub fn u16(&mut self, x: u16) {
        self.bytes(&x.to_le_bytes());
    }
    pub fn u32(&mut self, x: u32) {
        self.bytes(&x.to_le_bytes());
    }
    pub fn u64(&mut self, x: u64) {
        self.bytes(&x.to_le_bytes());
    }
    /// `x` as its bits.
    pub fn f64(&mut self, x: f64) {
        self.u64(x.to_bits());
    }
}

/// A read past the end: `at` is where the read started, `len` the number
/// of bytes there are.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Short {
    pub at: usize,
    pub len: usize,
}

/// Bytes being read, from a position on.
#[derive(Clone, Debug)]
pub struct LeReader<'a> {
    b: &'a [u8],
    at: usize,
}

impl<'a> LeReader<'a> {
    /// Reads `b` from byte `at` on.
    pub fn new(b: &'a [u8], at: usize) -> LeReader<'a> {
        LeReader { b, at }
    }
    /// The position of the next read.
    pub fn at(&self) -> usize {
        self.at
    }
    /// The number of bytes being read.
    pub fn len(&self) -> usize {
        self.b.len()
    }
    /// Whether there are no bytes at all.
    pub fn is_empty(&self) -> bool {
        self.b.is_empty()
    }
    /// The number of bytes after the position.
    pub fn remaining(&self) -> usize {
        self.b.len().saturating_sub(self.at)
    }
    /// The next `n` bytes.
    pub fn take(&mut self, n: usize) -> Result<&'a [u8], Short> {
        let short = Short { at: self.at, len: self.b.len() };
        let end = self.at.checked_add(n).filter(|&e| e <= self.b.len()).ok_or(short)?;
        let s = &self.b[self.at..end];
        self.at = end;
        Ok(s)
    }
    pub fn array<const N: usize>(&mut self) -> Result<[u8; N], Short> {
        let mut a = [0u8; N];
        a.copy_from_slice(self.take(N)?);
        Ok(a)
    }
    pub fn u8(&mut self) -> Result<u8, Short> {
        Ok(self.array::<1>()?[0])
    }
    pub fn u16(&mut self) -> Result<u16, Short> {
        Ok(u16::from_le_bytes(self.array()?))
    }
    pub fn u32(&mut self) -> Result<u32, Short> {
        Ok(u32::from_le_bytes(self.array()?))
    }
    pub fn u64(&mut self) -> Result<u64, Short> {
        Ok(u64::from_le_bytes(self.array()?))
    }
    /// An f64 from its bits.
    pub fn f64(&mut self) -> Result<f64, Short> {
        Ok(f64::from_bits(self.u64()?))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_come_back_bitwise_little_endian() {
        let mut w = LeWriter::default();
        w.u8(7);
        w.u16(0x0102);
        w.u32(0x0304_0506);
        w.u64(u64::MAX - 1);
        w.f64(-0.0);
        w.f64(f64::from_bits(0x7ff8_0000_0000_0001)); // a NaN with a payload
        assert_eq!(&w.0[..7], &[7, 0x02, 0x01, 0x06, 0x05, 0x04, 0x03]);
        let mut r = LeReader::new(&w.0, 0);
        assert_eq!((r.u8(), r.u16(), r.u32(), r.u64()), (Ok(7), Ok(0x0102), Ok(0x0304_0506), Ok(u64::MAX - 1)));
        assert_eq!(r.f64().map(f64::to_bits), Ok((-0.0f64).to_bits()));
        assert_eq!(r.f64().map(f64::to_bits), Ok(0x7ff8_0000_0000_0001));
        assert_eq!(r.remaining(), 0);
    }

    #[test]
    fn a_read_past_the_end_says_where_and_moves_nothing() {
        let b = [1u8, 2, 3];
        let mut r = LeReader::new(&b, 1);
        assert_eq!(r.u32(), Err(Short { at: 1, len: 3 }));
        assert_eq!(r.at(), 1);
        assert_eq!(r.take(usize::MAX), Err(Short { at: 1, len: 3 }));
        assert_eq!(r.u16(), Ok(0x0302));
    }
}
