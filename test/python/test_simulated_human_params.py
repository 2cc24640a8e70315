#!/usr/bin/python3
"""simulated_human's private parameters: the names it warns about are exactly those it does not
read, and the list it knows is the one its documentation gives."""
import re
import unittest

from multi_robot_guidance import simulated_human


class KnownParameters(unittest.TestCase):
    def test_unknown_names_are_the_unread_private_ones(self):
        names = ["/simulated_human/seed", "/simulated_human/sped", "/simulated_human/model",
                 "/simulated_human/extra/deep", "/other_node/sped", "/simulated_humanoid/x"]
        self.assertEqual(simulated_human.unknown_private_params(names, "/simulated_human"),
                         ["extra/deep", "sped"])
        self.assertEqual(simulated_human.unknown_private_params([], "/simulated_human"), [])

    def test_the_documented_parameters_are_the_known_ones(self):
        doc = simulated_human.__doc__
        start = doc.index("~graph_file (required)")
        end = doc.find("\n\n", start)
        block = doc[start:end if end >= 0 else len(doc)]  # the parameter list
        documented = set(re.findall(r"~([a-z_]+) \(", block))
        self.assertEqual(documented, set(simulated_human.KNOWN_PARAMS))


if __name__ == "__main__":
    unittest.main()
