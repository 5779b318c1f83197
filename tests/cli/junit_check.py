"""Reads a JUnit XML file as a CI consumer does (xml.etree), checks it against the required structure
of the Ant JUnit schema (one <testsuite>; its required attributes; properties, testcases, system-out,
system-err in that order; each testcase's name, classname and time; a failure's type), and prints what
it holds as JSON. With a second argument, a `dasr export` CSV, also prints its rows' trial, outcome
and detail. Exits 1 naming the first departure from the schema."""
import csv
import json
import re
import sys
import xml.etree.ElementTree as ET

DECIMAL = re.compile(r"^[0-9]+(\.[0-9]+)?$")
TIMESTAMP = re.compile(r"^[0-9]{4}-[0-9]{2}-[0-9]{2}T[0-9]{2}:[0-9]{2}:[0-9]{2}$")


def demand(condition, what):
    if not condition:
        print("not JUnit: " + what)
        sys.exit(1)


suite = ET.parse(sys.argv[1]).getroot()
demand(suite.tag == "testsuite", "the root is <%s>, not <testsuite>" % suite.tag)
for key in ("name", "timestamp", "hostname", "tests", "failures", "errors", "time"):
    demand(suite.get(key), "testsuite has no %s" % key)
for key in ("tests", "failures", "errors"):
    demand(suite.get(key).isdigit(), "testsuite %s=%r is not an integer" % (key, suite.get(key)))
demand(DECIMAL.match(suite.get("time")), "testsuite time=%r is not a decimal" % suite.get("time"))
demand(TIMESTAMP.match(suite.get("timestamp")), "timestamp=%r is not YYYY-MM-DDThh:mm:ss" % suite.get("timestamp"))
tags = [child.tag for child in suite]
demand(tags[:1] == ["properties"] and tags[-2:] == ["system-out", "system-err"], "children out of order: %s" % tags)
demand(all(t == "testcase" for t in tags[1:-2]), "unexpected children: %s" % tags)
for prop in suite.find("properties"):
    demand(prop.tag == "property" and prop.get("name") and prop.get("value") is not None, "bad property %s" % prop.attrib)

cases = []
for case in suite.findall("testcase"):
    for key in ("name", "classname", "time"):
        demand(case.get(key), "testcase %s has no %s" % (case.attrib, key))
    demand(DECIMAL.match(case.get("time")), "testcase time=%r is not a decimal" % case.get("time"))
    results = list(case)
    demand(len(results) <= 1 and all(r.tag in ("failure", "error", "skipped") for r in results),
           "testcase %s holds %s" % (case.get("name"), [r.tag for r in results]))
    entry = {"name": case.get("name"), "classname": case.get("classname")}
    if results and results[0].tag == "failure":
        demand(results[0].get("type"), "failure of %s has no type" % case.get("name"))
        entry["failure"] = {"type": results[0].get("type"), "message": results[0].get("message"), "text": results[0].text}
    cases.append(entry)

failed = sum(1 for c in cases if "failure" in c)
demand(int(suite.get("tests")) == len(cases), "tests=%s but %d testcases" % (suite.get("tests"), len(cases)))
demand(int(suite.get("failures")) == failed, "failures=%s but %d failures" % (suite.get("failures"), failed))
out = {"name": suite.get("name"), "tests": int(suite.get("tests")), "failures": failed, "cases": cases,
       "system_out": suite.find("system-out").text or ""}
if len(sys.argv) > 2:
    with open(sys.argv[2], newline="") as f:
        out["rows"] = [{"trial": int(r["trial"]), "outcome": r["outcome"], "detail": r["detail"]} for r in csv.DictReader(f)]
print(json.dumps(out))
