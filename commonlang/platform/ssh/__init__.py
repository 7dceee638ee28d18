"""SSH deployment (SDK): copy a program to a Linux robot with scp and start it over
ssh (deploy.py), the deployer any SSH robot extends (deployer.py), and what a
failed ssh run means (failures.py)."""
