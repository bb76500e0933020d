"""Pure, vectorised numpy physics: arrays (or small dataclasses) in, arrays out."""
