# Component runtime and components
