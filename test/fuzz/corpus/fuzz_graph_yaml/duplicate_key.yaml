- id: 0
  x: 0
  y: 0
  edges: [1]
- id: 1
  x: 2
  y: 0
  x: 9
  edges: [0]
