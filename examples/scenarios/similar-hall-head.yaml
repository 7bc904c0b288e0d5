# Wrong-side start, standing, in halls that look alike from the twins (docs/simulator.md, twin_similarity).
base: wrong-side-head
room_twin_similarity: 0.6
