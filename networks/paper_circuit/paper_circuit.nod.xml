<nodes>
    <node id="n0" x="0.00" y="0.00" type="priority"/>
    <node id="n1" x="119.10" y="33.15" type="priority"/>
    <node id="n2" x="68.50" y="128.68" type="priority"/>
    <node id="n3" x="-59.24" y="86.84" type="priority"/>
</nodes>
