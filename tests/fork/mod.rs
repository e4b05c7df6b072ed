mod invariants;
mod state;
