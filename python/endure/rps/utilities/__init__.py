"""Barrier certificates, controllers, mappings, graphs, sensors and helpers of endure.rps."""
