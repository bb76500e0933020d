body:
  mass: ÿþ
