# Empty spec: only this comment, no sections.
