run:
  seed: 1
---
run:
  seed: 2
