"""The GTernal robot drawing of endure.rps."""
