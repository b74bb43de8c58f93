// replaced by the loaders
