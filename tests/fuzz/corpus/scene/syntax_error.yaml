name: "unterminated
