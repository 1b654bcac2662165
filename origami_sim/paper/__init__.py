"""The paper's analysis reproduced and corrected (:mod:`.report`: the figures, tables and
claims of docs/paper_reproduction.md). Beside the envs: it may import the simulation and the
outputs, and nothing imports it but the command line.
"""
