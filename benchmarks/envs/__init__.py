"""Our Fetch-equivalent envs against the anchor: equivalence, speed, instruction counts."""
