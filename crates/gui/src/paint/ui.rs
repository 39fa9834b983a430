//! The paint brush window (thesis fig. A.5).
