<?xml version='1.0'?>
<dataset><images>
<image file='a.jpg'>
<box top='10' left='20' width='40' height='40'>
<part name='00' x='20' y='10'/>
<part name='01' x='21' y='10'/>
<part name='02' x='22' y='11'/>
<part name='03' x='23' y='11'/>
<part name='04' x='24' y='12'/>
<part name='05' x='25' y='12'/>
<part name='06' x='26' y='13'/>
<part name='07' x='27' y='13'/>
<part name='08' x='28' y='14'/>
<part name='09' x='29' y='14'/>
<part name='10' x='20' y='15'/>
<part name='11' x='21' y='15'/>
<part name='12' x='22' y='16'/>
<part name='13' x='23' y='16'/>
<part name='14' x='24' y='17'/>
<part name='15' x='25' y='17'/>
<part name='16' x='26' y='18'/>
<part name='17' x='27' y='18'/>
<part name='18' x='28' y='19'/>
<part name='19' x='29' y='19'/>
<part name='20' x='20' y='20'/>
<part name='21' x='21' y='20'/>
<part name='22' x='22' y='21'/>
<part name='23' x='23' y='21'/>
<part name='24' x='24' y='22'/>
<part name='25' x='25' y='22'/>
<part name='26' x='26' y='23'/>
<part name='27' x='27' y='23'/>
<part name='28' x='28' y='24'/>
<part name='29' x='29' y='24'/>
<part name='30' x='20' y='25'/>
<part name='31' x='21' y='25'/>
<part name='32' x='22' y='26'/>
<part name='33' x='23' y='26'/>
<part name='34' x='24' y='27'/>
<part name='35' x='25' y='27'/>
<part name='36' x='26' y='28'/>
<part name='37' x='27' y='28'/>
<part name='38' x='28' y='29'/>
<part name='39' x='29' y='29'/>
<part name='40' x='20' y='30'/>
<part name='41' x='21' y='30'/>
<part name='42' x='22' y='31'/>
<part name='43' x='23' y='31'/>
<part name='44' x='24' y='32'/>
<part name='45' x='25' y='32'/>
<part name='46' x='26' y='33'/>
<part name='47' x='27' y='33'/>
<part name='48' x='28' y='34'/>
<part name='49' x='29' y='34'/>
<part name='50' x='20' y='35'/>
<part name='51' x='21' y='35'/>
<part name='52' x='22' y='36'/>
<part name='53' x='23' y='36'/>
<part name='54' x='24' y='37'/>
<part name='55' x='25' y='37'/>
<part name='56' x='26' y='38'/>
<part name='57' x='27' y='38'/>
<part name='58' x='28' y='39'/>
<part name='59' x='29' y='39'/>
<part name='60' x='20' y='40'/>
<part name='61' x='21' y='40'/>
<part name='62' x='22' y='41'/>
<part name='63' x='23' y='41'/>
<part name='64' x='24' y='42'/>
<part name='65' x='25' y='42'/>
<part name='66' x='26' y='43'/>
<part name='67' x='27' y='43'/>
</box>
<box top='1' left='1' width='5' height='5'/>
</image>
</images></dataset>
