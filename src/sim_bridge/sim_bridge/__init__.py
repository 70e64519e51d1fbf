"""PyBullet Husky simulator and shared scenario tools."""
