"""Training: data generation with the World + Expert, and one loop per model."""
