armbench: 1
study: [unclosed
  id: x
