"""models/egopose_syndrill.json agrees with the runtime and with itself: the threshold it records
as chosen is the engine's default, the threshold was chosen on a split other than the test one,
and no machine-specific path is left in it (docs/syndrill.md, "Choosing the threshold")."""
import json
import re
import unittest
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
PROVENANCE = ROOT / "models" / "egopose_syndrill.json"
DECODER = ROOT / "platform" / "post" / "decoder.h"


def engine_default_threshold():
    found = re.search(r"kDefaultScoreThreshold\s*=\s*([0-9.]+)f", DECODER.read_text())
    if not found:
        raise AssertionError(f"no kDefaultScoreThreshold in {DECODER}")
    return float(found.group(1))


class ShippedProvenanceTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.text = PROVENANCE.read_text()  # a missing file fails here
        cls.record = json.loads(cls.text)

    def test_chosen_threshold_is_the_engine_default(self):
        default = engine_default_threshold()
        self.assertAlmostEqual(self.record["score_threshold"], default, places=6)
        self.assertAlmostEqual(self.record["threshold_choice"]["chosen"], default, places=6)

    def test_tuned_on_another_split_than_tested(self):
        self.assertNotEqual(self.record["threshold_choice"]["seed"], self.record["test"]["seed"])

    def test_records_the_paper_input_size_and_a_precision(self):
        self.assertEqual(self.record["input_size"], 256)
        self.assertIn(self.record["precision"], ("fp16", "fp32"))

    def test_no_machine_specific_paths(self):
        for prefix in ("/work/", "/home/", "/tmp/", "/root/"):
            self.assertNotIn(prefix, self.text)


if __name__ == "__main__":
    unittest.main()
