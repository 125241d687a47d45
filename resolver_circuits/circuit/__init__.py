"""Circuit lowering: Resolver IR -> one neutral ``Circuit`` model (stages, parts, nets, values).

The netlist writer, the schematic and the BOM all read that model; nothing else describes the
circuit.
"""
