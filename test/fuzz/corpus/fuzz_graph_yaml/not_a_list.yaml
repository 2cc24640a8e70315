id: 0
x: 0
